"""`xabsl compile --cpp-header`: C++ hosts for the fixture and the example, written against the
generated headers, compile, bind everything in one registerAll() call and run the behaviors; a
renamed symbol or basic behavior makes the same host fail to compile."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from fixture_paths import TINY_SOCCER
from xabsl.cli import main

ROOT = Path(__file__).resolve().parents[2]
HOSTS = Path(__file__).resolve().parent / "hosts"
ENGINE_LIBRARY = ROOT / "build" / "cpp" / "libxabsl_engine.a"
EXAMPLE = ROOT / "examples" / "behaviors" / "soccer" / "agents.xabsl"


def _generate(agents: Path, out: Path, header: str) -> Path:
    ic = out / "behavior.ic"
    assert main(["compile", str(agents), "-o", str(ic), "--cpp-header", str(out / header)]) == 0
    return ic


def _build(host: str, out: Path) -> subprocess.CompletedProcess:
    assert ENGINE_LIBRARY.is_file(), "the C++ build is missing: run scripts/cpp-build"
    compiler = shutil.which("g++")
    assert compiler, "g++ is missing: run scripts/setup"
    return subprocess.run([compiler, "-std=c++17", "-Wall", "-Wextra", "-Wpedantic", "-Werror",
                           "-I", str(ROOT / "runtime_cpp" / "include"), "-I", str(out),
                           str(HOSTS / host), str(ENGINE_LIBRARY), "-lcrypto", "-o", str(out / "host")],
                          capture_output=True, text=True)


def _run(out: Path, *args: str) -> list[str]:
    proc = subprocess.run([str(out / "host"), *args], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return proc.stdout.splitlines()


def test_fixture_host_binds_every_symbol_with_one_call(tmp_path):
    ic = _generate(TINY_SOCCER / "agents.xabsl", tmp_path, "tiny_soccer_binding.h")
    build = _build("tiny_soccer_host.cpp", tmp_path)
    assert build.returncode == 0, build.stderr
    assert _run(tmp_path, str(ic)) == [
        "loaded agent=soccer",
        # before the kick-off: wait (stand_still), then support: go_to_ball searching, then approaching
        "tick 0 motion.type=0 motion.speed=0 led.ball=0 calls: stand_still()",
        "tick 1 motion.type=0 motion.speed=0 led.ball=0 calls: stand_still()",
        "tick 2 motion.type=1 motion.speed=0 led.ball=0 calls: walk(0,0,40)",
        "tick 3 motion.type=1 motion.speed=150 led.ball=1 calls: walk(150,0,0)",
        "tick 4 motion.type=1 motion.speed=150 led.ball=1 calls: walk(150,0,0)",
        "tick 5 motion.type=1 motion.speed=150 led.ball=1 calls: walk(150,0,0)",
    ]


def test_example_host_runs_the_soccer_agent(tmp_path):
    ic = _generate(EXAMPLE, tmp_path, "soccer_binding.h")
    header = (tmp_path / "soccer_binding.h").read_text()
    assert "enum class GameState : int" in header and "class Functions" in header
    build = _build("soccer_host.cpp", tmp_path)
    assert build.returncode == 0, build.stderr
    lines = _run(tmp_path, str(ic), "soccer")
    assert len(lines) == 40 and not [line for line in lines if line.startswith(("error", "message"))]
    ready, playing = lines[:10], lines[10:]
    assert all("calls: go_to_point_avoiding" not in line for line in ready)
    assert all("calls: go_to_point_avoiding" in line for line in playing)
    assert all("led.ball_seen=1" in line for line in lines)  # the output follows the bound input
    assert len({line.split(" head=")[1].split(",")[0] for line in lines}) > 10  # head follows the ball


@pytest.mark.parametrize("old,new,named", [("ball.seen", "ball.visible", "ball_seen"),
                                           ("stand_still", "stand_calmly", "stand_still")])
def test_a_renamed_symbol_fails_at_compile_time(tmp_path, old, new, named):
    behavior = tmp_path / "behavior"
    shutil.copytree(TINY_SOCCER, behavior, ignore=shutil.ignore_patterns("expected"))
    for source in behavior.rglob("*.xabsl"):
        source.write_text(source.read_text().replace(old, new))
    _generate(behavior / "agents.xabsl", tmp_path, "tiny_soccer_binding.h")
    build = _build("tiny_soccer_host.cpp", tmp_path)
    assert build.returncode != 0
    assert named in build.stderr
