"""Hostile and odd input: any bytes in a source file, include paths included, give diagnostics
through `xabsl check` and `xabsl compile`, never a traceback."""
from __future__ import annotations

import json
import shutil

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from xabsl.cli import main
from xabsl.compiler.workspace import Workspace

from .project_builder import AGENTS, write_project

ODD_INCLUDE_PATHS = {
    "nul": b"a\x00b.xabsl",
    "nul only": b"\x00.xabsl",
    "invalid utf-8": b"\xff\xfe\x80.xabsl",
    "control characters": b"\x1b[31m\x07\x08.xabsl",
    "name too long": b"x" * 300 + b".xabsl",
    "path too long": b"d/" * 3000 + b"x.xabsl",
    "a directory": b"dir.xabsl",
    "above the root": b"/../../../../../../nowhere.xabsl",
    "home": b"~/nowhere.xabsl",
    "only the suffix": b".xabsl",
    "empty": b"",
    "newline": b"a\nb.xabsl",
}


def _run(tmp_path, capsys, *argv: str) -> tuple[int, str]:
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out + out.err


def _check_and_compile(root, capsys, out_dir) -> list[dict]:
    """Check (text and json) and compile `root`; both must end with an exit status, not raise."""
    code, text = _run(out_dir, capsys, "check", str(root))
    assert code in (0, 1), text
    code, text = _run(out_dir, capsys, "check", "--format", "json", str(root))
    assert code in (0, 1), text
    diagnostics = json.loads(text)
    code, text = _run(out_dir, capsys, "compile", str(root), "-o", str(out_dir / "out.ic"),
                      "--symbol-table", str(out_dir / "out.syms"))
    assert code in (0, 1), text
    assert "Traceback" not in text and "internal error" not in text
    return diagnostics


def _project_with_include(tmp_path, raw: bytes):
    root = write_project(tmp_path)
    (tmp_path / "dir.xabsl").mkdir()
    (tmp_path / "agents.xabsl").write_bytes(b'include "' + raw + b'";\n' + AGENTS.encode())
    return root


@pytest.mark.parametrize("raw", list(ODD_INCLUDE_PATHS.values()), ids=list(ODD_INCLUDE_PATHS))
def test_odd_include_paths_are_diagnostics(tmp_path, capsys, raw):
    root = _project_with_include(tmp_path, raw)
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    diagnostics = _check_and_compile(root, capsys, out_dir)
    assert any(d["severity"] == "error" for d in diagnostics)
    assert not (out_dir / "out.ic").exists()
    # messages quote the path with control characters escaped
    assert all("\x00" not in d["message"] and "\x1b" not in d["message"] for d in diagnostics)


def test_a_nul_byte_in_an_include_path_has_its_own_code(tmp_path, capsys):
    root = _project_with_include(tmp_path, b"a\x00b.xabsl")
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    [found] = [d for d in _check_and_compile(root, capsys, out_dir) if d["code"] == "XB112"]
    assert "NUL" in found["message"] and found["span"]["line"] == 1


def test_a_name_too_long_has_its_own_code(tmp_path, capsys):
    root = _project_with_include(tmp_path, b"x" * 300 + b".xabsl")
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    assert any(d["code"] == "XB112" and "too long" in d["message"]
               for d in _check_and_compile(root, capsys, out_dir))


@pytest.mark.parametrize("text", ['include "a\ud800b.xabsl";\n', 'include "\udcff.xabsl";\n',
                                  'include "a\x00b.xabsl";\n'], ids=["lone surrogate", "escaped byte", "nul"])
def test_an_editor_buffer_with_an_impossible_include_path(tmp_path, text):
    """A buffer from the editor is any string, lone surrogates included."""
    root = write_project(tmp_path)
    workspace = Workspace(root)
    workspace.set_buffer(root, text + AGENTS)
    analysis = workspace.analyze()
    assert any(d.is_error and d.span is not None and d.span.line == 1 for d in analysis.diagnostics)
    for d in analysis.diagnostics:
        d.message.encode("utf-8")  # printable: no lone surrogates in messages


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(raw=st.binary(max_size=40), suffix=st.sampled_from([b".xabsl", b".yabsl", b""]))
def test_any_bytes_as_an_include_path(tmp_path_factory, capsys, raw, suffix):
    tmp = tmp_path_factory.mktemp("include")
    # mostly with a source suffix: without one the path is refused before it is resolved
    root = _project_with_include(tmp, raw.replace(b'"', b"'") + suffix)
    out_dir = tmp / "out"
    out_dir.mkdir()
    _check_and_compile(root, capsys, out_dir)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.binary(max_size=200), where=st.sampled_from(["agents.xabsl", "o.xabsl", "syms.xabsl"]),
       at=st.integers(0, 400))
def test_any_bytes_in_a_source_file(tmp_path_factory, capsys, data, where, at):
    tmp = tmp_path_factory.mktemp("source")
    root = write_project(tmp)
    original = (tmp / where).read_bytes()
    at = min(at, len(original))
    (tmp / where).write_bytes(original[:at] + data + original[at:])
    out_dir = tmp / "out"
    out_dir.mkdir()
    _check_and_compile(root, capsys, out_dir)
    shutil.rmtree(tmp)
