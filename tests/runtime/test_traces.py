"""`xabsl run` through the binding reproduces every reference trace of tiny_soccer."""
import io
import os
import subprocess
import sys

import pytest

from xabsl.runtime.trace import ExitStatus, run_trace

CASES = [(a, s, h) for a in ("soccer", "striker_test") for s in (1, 2) for h in (1, 30)]


def _trace(ic, **kw):
    out, err = io.StringIO(), io.StringIO()
    args = dict(syms=None, agent=None, ticks=500, seed=1, hold=1, summary=False)
    args.update(kw)
    rc = run_trace(str(ic), out=out, err=err, **args)
    return rc, out.getvalue(), err.getvalue()


@pytest.mark.parametrize("agent,seed,hold", CASES)
def test_reference_trace(tiny_soccer, agent, seed, hold):
    rc, out, err = _trace(tiny_soccer / "tiny_soccer.ic", agent=agent, seed=seed, hold=hold)
    assert rc == ExitStatus.OK, err
    lines = [line for line in out.splitlines(keepends=True) if not line.startswith("#")]
    expected = (tiny_soccer / f"{agent}.seed{seed}.hold{hold}.txt").read_text()
    assert "".join(lines) == expected


def test_cli_subprocess(tiny_soccer):
    env = dict(os.environ, SKBUILD_EDITABLE_VERBOSE="0")
    p = subprocess.run([sys.executable, "-m", "xabsl.runtime.run_command", "--ic", str(tiny_soccer / "tiny_soccer.ic"),
                        "--agent", "striker_test", "--ticks", "500", "--seed", "2", "--hold", "30"],
                       capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr
    lines = [line for line in p.stdout.splitlines(keepends=True) if line[:1].isdigit()]
    assert "".join(lines) == (tiny_soccer / "striker_test.seed2.hold30.txt").read_text()


def test_summary_checksum_matches_trace_run(tiny_soccer):
    rc, out, _ = _trace(tiny_soccer / "tiny_soccer.ic", ticks=300, summary=True)
    assert rc == 0
    assert out.startswith("summary ticks=300 seed=1 ") and out.count("\n") == 1
    rc2, out2, _ = _trace(tiny_soccer / "tiny_soccer.ic", ticks=300, summary=True)
    assert out.split("checksum=")[1] == out2.split("checksum=")[1]


def test_exit_statuses(tiny_soccer, tmp_path):
    ic = tiny_soccer / "tiny_soccer.ic"
    assert _trace(ic, agent="nobody", ticks=1)[0] == ExitStatus.UNKNOWN_AGENT
    assert "soccer striker_test" in _trace(ic, agent="nobody", ticks=1)[2]
    assert _trace(tmp_path / "missing.ic", ticks=1)[0] == ExitStatus.BAD_ARGUMENTS
    broken = tmp_path / "broken.ic"
    broken.write_text("0 0 1 x")
    (tmp_path / "broken.syms").write_text((tiny_soccer / "tiny_soccer.syms").read_text())
    rc, _, err = _trace(broken, ticks=1)
    assert rc == ExitStatus.LOAD_FAILED
    assert "unexpected-end" in err
    bad_syms = tmp_path / "bad.syms"
    bad_syms.write_text("frobnicate x\n")
    assert _trace(ic, syms=str(bad_syms), ticks=1)[0] == ExitStatus.BAD_ARGUMENTS


def test_register_adds_run_subcommand():
    import argparse

    from xabsl.runtime import run_command

    parser = argparse.ArgumentParser()
    run_command.register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["run", "--ic", "a.ic", "--ticks", "5", "--summary"])
    assert args.ticks == 5 and args.summary and args.syms is None and args.hold == 1
    assert args.handler is run_command.run
