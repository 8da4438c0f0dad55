"""Source to behavior: our compiler's intermediate code, run by our engine (C++ driver and binding)."""
from __future__ import annotations

import io
import subprocess
from pathlib import Path

import pytest

from fixture_paths import TINY_SOCCER as FIXTURE
from xabsl.cli import main
from xabsl.runtime.trace import ExitStatus, run_trace

ROOT = Path(__file__).resolve().parents[2]
XABSL_RUN = ROOT / "build" / "cpp" / "xabsl-run"
EXAMPLE = ROOT / "examples" / "behaviors" / "soccer" / "agents.xabsl"


def _compile(agents: Path, out: Path) -> tuple[Path, Path]:
    ic, syms = out / "behavior.ic", out / "behavior.syms"
    assert main(["compile", str(agents), "-o", str(ic), "--symbol-table", str(syms)]) == 0
    return ic, syms


def _binding_trace(ic: Path, syms: Path, **kw) -> str:
    out, err = io.StringIO(), io.StringIO()
    args = dict(agent=None, ticks=300, seed=1, hold=1, summary=False)
    args.update(kw)
    assert run_trace(str(ic), syms=str(syms), out=out, err=err, **args) == ExitStatus.OK, err.getvalue()
    return "".join(line for line in out.getvalue().splitlines(keepends=True) if not line.startswith("#"))


def _driver_trace(ic: Path, syms: Path, agent: str, ticks: int, seed: int, hold: int) -> str:
    proc = subprocess.run([str(XABSL_RUN), "--ic", str(ic), "--syms", str(syms), "--agent", agent,
                           "--ticks", str(ticks), "--seed", str(seed), "--hold", str(hold)],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    return "".join(line for line in proc.stdout.splitlines(keepends=True) if not line.startswith("#"))


@pytest.mark.parametrize("agent,seed,hold", [("soccer", 1, 30), ("striker_test", 2, 1)])
def test_fixture_from_source_reproduces_the_reference_trace(tmp_path, agent, seed, hold):
    ic, syms = _compile(FIXTURE / "agents.xabsl", tmp_path)
    expected = (FIXTURE / "expected" / f"{agent}.seed{seed}.hold{hold}.txt").read_text()
    assert _binding_trace(ic, syms, agent=agent, ticks=500, seed=seed, hold=hold) == expected


@pytest.mark.parametrize("agent", ["soccer", "passing_challenge"])
def test_example_behavior_runs_the_same_in_both_engines(tmp_path, agent):
    assert XABSL_RUN.exists(), "the C++ build is missing: run scripts/cpp-build"
    ic, syms = _compile(EXAMPLE, tmp_path)
    python = _binding_trace(ic, syms, agent=agent, ticks=300, seed=3, hold=10)
    native = _driver_trace(ic, syms, agent, 300, 3, 10)
    assert python == native
    lines = python.splitlines()
    assert len(lines) == 300
    # the behavior does something: more than one activation tree over the run
    assert len({line.split(" | ")[1] for line in lines}) > 1
