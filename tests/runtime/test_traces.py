"""`xabsl run` through the binding reproduces every reference trace of tiny_soccer."""
import io
import os
import re
import struct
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


MASK = (1 << 64) - 1


def _mix(z):
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


def _fnv(name):
    h = 0xcbf29ce484222325
    for byte in name.encode():
        h = ((h ^ byte) * 0x100000001b3) & MASK
    return h


def _fold_tree(tree, c):
    """Folds one TREE field (docs/engine-trace.md) into c, parsing as it goes."""
    pos = 0

    def name():
        nonlocal pos
        m = re.compile(r"[^(){}:,@| ]+").match(tree, pos)
        pos = m.end()
        return m.group()

    def node(c):
        nonlocal pos
        if tree[pos] == "@":
            pos += 1
            return _mix(c ^ _fnv(name()) ^ 0x5bd1e995)
        c = _mix(c ^ _fnv(name()))
        if pos < len(tree) and tree[pos] == "(":
            pos = tree.index(")", pos) + 1
        if pos < len(tree) and tree[pos] == ":":
            pos += 1
            c = _mix(c ^ _fnv(name()))
            if pos < len(tree) and tree[pos] == "{":
                pos += 1
                c = node(c)
                while tree[pos] == ",":
                    pos += 1
                    c = node(c)
                assert tree[pos] == "}"
                pos += 1
        return c

    c = node(c)
    while pos < len(tree):
        assert tree[pos] == ","
        pos += 1
        c = node(c)
    return c


def _output_kinds(ic, syms):
    """Output symbol -> 'd' / 'b' / enumeration element values, external and internal."""
    enums, kinds = {}, {}
    for line in syms.read_text().splitlines():
        words = line.split()
        if words[:1] == ["enum"]:
            enums[words[1]] = {e: j for j, e in enumerate(words[2:])}
        elif words[:1] in (["dout"], ["bout"]):
            kinds[words[1]] = words[0][0]
        elif words[:1] == ["eout"]:
            kinds[words[2]] = enums[words[1]]
    lines = [line.strip() for line in ic.read_text().splitlines()]
    at = lines.index("", 1) + 1  # after the comment: internal enumerations, then internal symbols
    for _ in range(int(lines[at])):
        words = lines[at + 1].split()
        enums[words[0]] = {e: j for j, e in enumerate(words[2:])}
        at += 1
    for line in lines[at + 2:at + 2 + int(lines[at + 1])]:
        kind, enum_or_name, *rest = line.split()
        kinds[rest[0] if kind == "e" else enum_or_name] = enums[enum_or_name] if kind == "e" else kind
    return kinds


def _spec_checksum(trace, kinds):
    c = 0xC0FFEE
    for line in trace.splitlines():
        _, tree, _, out = line.split(" | ")
        c = _fold_tree(tree, c)
        for item in out.split():
            name, value = item.split("=", 1)
            kind = kinds[name]
            if kind == "d":
                x = struct.unpack("<Q", struct.pack("<d", float(value)))[0]
            elif kind == "b":
                x = int(value)
            else:
                x = (int(value[1:]) if value.startswith("#") else kind[value]) & MASK
            c = _mix(c ^ x)
    return f"{c:016x}"


@pytest.mark.parametrize("agent,seed,hold", CASES)
def test_summary_checksum_is_the_spec_fold_of_the_reference_trace(tiny_soccer, agent, seed, hold):
    """The checksum of --summary, recomputed from the reference trace by the rule of docs/engine-trace.md."""
    ic = tiny_soccer / "tiny_soccer.ic"
    kinds = _output_kinds(ic, tiny_soccer / "tiny_soccer.syms")
    expected = _spec_checksum((tiny_soccer / f"{agent}.seed{seed}.hold{hold}.txt").read_text(), kinds)
    rc, out, err = _trace(ic, agent=agent, seed=seed, hold=hold, summary=True)
    assert rc == ExitStatus.OK, err
    assert re.search(r"checksum=([0-9a-f]{16})", out).group(1) == expected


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
