"""The browser knows every completion kind the server sends, and no other (the editor's
COMPLETION_TYPES table against xabsl.lang.completion.CompletionKind)."""
from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest

from xabsl.lang.completion import CompletionKind

REPO = Path(__file__).resolve().parents[2]


def test_every_completion_kind_has_an_icon_in_the_browser():
    if shutil.which("node") is None:
        pytest.fail("node is not installed (scripts/setup installs it)")
    script = ("import { COMPLETION_TYPES } from './editor/static/js/language-features.js';"
              "process.stdout.write(JSON.stringify(Object.keys(COMPLETION_TYPES)));")
    result = subprocess.run(["node", "--input-type=module", "-e", script], capture_output=True, text=True,
                            timeout=60, cwd=REPO)
    assert result.returncode == 0, result.stderr
    assert sorted(json.loads(result.stdout)) == sorted(kind.value for kind in CompletionKind)
