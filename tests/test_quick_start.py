"""The README's two commands: `scripts/ide` (set up, then the IDE on the bundled example) and
`scripts/test` (set up, then every test). The set-up they share must be a quick no-op on a machine
that is already set up, and `scripts/ide` must serve the soccer example."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import time
import urllib.request
from pathlib import Path

from bench.ide_server import free_port

REPO = Path(__file__).resolve().parents[1]


def run_setup() -> subprocess.CompletedProcess:
    return subprocess.run(["bash", "scripts/setup"], cwd=REPO, capture_output=True, text=True, timeout=900)


def test_setup_a_second_time_redoes_nothing():
    first = run_setup()
    assert first.returncode == 0, first.stderr
    again = run_setup()
    assert again.returncode == 0, again.stderr
    # Each step announces itself with "== ..." only when it has work to do.
    assert "== " not in again.stdout, again.stdout


def test_scripts_share_the_setup():
    for script in ("scripts/ide", "scripts/test", ".ci/run"):
        text = (REPO / script).read_text()
        assert "bash scripts/setup" in text or "bash scripts/test" in text, script
    assert "scripts/ide" in (REPO / "README.md").read_text()


def test_ide_script_serves_the_bundled_example():
    port = free_port()
    process = subprocess.Popen(["bash", "scripts/ide", "--no-browser", "--port", str(port)], cwd=REPO,
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                               start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while True:
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/api/project", timeout=1) as response:
                    info = json.load(response)
                break
            except OSError:
                assert process.poll() is None, process.stdout.read()
                assert time.monotonic() < deadline, "scripts/ide did not start the IDE"
                time.sleep(0.2)
        assert info["name"] == "soccer"
        assert info["agents"] == "agents.xabsl"
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGTERM)  # the script's group: bash and the server it exec'd
        process.wait(timeout=20)
        process.stdout.close()
