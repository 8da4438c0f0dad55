"""`xabsl edit DIR` as a child process on a loopback port, for the IDE's browser tests, the
benchmarks that drive the IDE in Chromium and the screenshot script."""
from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path
from typing import Mapping

REPO = Path(__file__).resolve().parents[1]
EXAMPLE = REPO / "examples" / "behaviors" / "soccer"


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def copy_example(target: Path, source: Path = EXAMPLE) -> Path:
    """A copy of a behavior (the bundled soccer example by default) without its build outputs."""
    shutil.copytree(source, target, ignore=shutil.ignore_patterns("expected", "build"))
    return target


class IdeServer:
    """`xabsl edit DIR` as a child process on a loopback port (a free one unless given), started
    and answering when the constructor returns; its output goes to `log`."""

    def __init__(self, root: Path, log: Path, port: int | None = None, *, start_timeout: float = 20,
                 environment: Mapping[str, str] | None = None):
        self.root = root
        self.log_path = log
        self._log = open(log, "w")
        self.port = port or free_port()
        self.url = f"http://127.0.0.1:{self.port}/"
        base = os.environ if environment is None else environment
        paths = [str(REPO)] + ([base["PYTHONPATH"]] if base.get("PYTHONPATH") else [])
        env = {**base, "PYTHONPATH": os.pathsep.join(paths)}
        self.process = subprocess.Popen(
            [sys.executable, "-m", "editor.server.edit_command", str(root), "--port", str(self.port),
             "--no-browser"], cwd=REPO, env=env, stdout=self._log, stderr=subprocess.STDOUT)
        deadline = time.monotonic() + start_timeout
        while True:
            try:
                urllib.request.urlopen(self.url + "api/project", timeout=1).read()
                return
            except OSError:
                if self.process.poll() is not None or time.monotonic() > deadline:
                    self.stop()
                    raise RuntimeError(f"xabsl edit did not start: {self.log_path.read_text()}")
                time.sleep(0.1)

    def stop(self) -> None:
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self._log.close()
