"""The IC and symbol table of every golden behavior, byte for byte, read back and loaded.

tiny_soccer's expected files come from the reference compiler; the worked example's IC is the
one printed in the IC spec (section 13.2); the other cases are our own goldens, reviewed against
the spec when they were written.
"""
from __future__ import annotations

import hashlib
import subprocess

import pytest

from golden_cases import (OWN_CASES, case_paths, check_golden, compile_ok, ENGINE, require_engine)
from ic_reader import read_ic
from xabsl.compiler.backends.ic import emit_ic
from xabsl.compiler.backends.symtab import emit_symtab

CASES = ["tiny_soccer"] + OWN_CASES


@pytest.mark.parametrize("case", CASES)
def test_ic_byte_for_byte(case):
    agents, expected_ic, _ = case_paths(case)
    model = compile_ok(agents).model
    check_golden(expected_ic, emit_ic(model).encode("ascii"), writable=case != "tiny_soccer")


@pytest.mark.parametrize("case", CASES)
def test_symbol_table(case):
    agents, _, expected_syms = case_paths(case)
    text = emit_symtab(compile_ok(agents).model)
    if case == "tiny_soccer":
        # Same lines; the order of declaration lines is free, parameter lines follow their owner.
        assert _blocks(text) == _blocks(expected_syms.read_text())
        assert text.endswith("\n") and "\r" not in text
    else:
        check_golden(expected_syms, text.encode("ascii"), writable=True)


def _blocks(text: str) -> set[tuple[str, ...]]:
    """Declaration lines with their parameter lines, as an unordered set of blocks."""
    blocks: list[list[str]] = []
    for line in text.splitlines():
        if line.split(" ")[0] in ("pd", "pb", "pe"):
            blocks[-1].append(line)
        else:
            blocks.append([line])
    return {tuple(b) for b in blocks}


@pytest.mark.parametrize("case", CASES)
def test_reader_accepts(case):
    agents, _, _ = case_paths(case)
    model = compile_ok(agents).model
    program = read_ic(emit_ic(model), emit_symtab(model))
    assert [a for a, _ in program.agents] == [a.name for a in model.agents]
    assert sorted(program.options) == sorted(model.options)


@pytest.mark.parametrize("case", CASES)
def test_engine_loads(case, tmp_path):
    require_engine()
    agents, _, _ = case_paths(case)
    model = compile_ok(agents).model
    ic = tmp_path / "behavior.ic"
    syms = tmp_path / "behavior.syms"
    ic.write_bytes(emit_ic(model).encode("ascii"))
    syms.write_text(emit_symtab(model))
    assert model.agents, "a golden case without an agent loads nothing in the engine"
    for agent in model.agents:
        run = subprocess.run([str(ENGINE), "--ic", str(ic), "--syms", str(syms), "--agent", agent.name,
                              "--ticks", "50", "--summary"], capture_output=True, text=True, timeout=60)
        assert run.returncode == 0, run.stderr


def test_worked_example_golden_is_the_spec_text():
    """The golden IC of the worked example is exactly what the spec prints (its stated hash)."""
    _, expected, _ = case_paths("worked_example")
    data = expected.read_bytes()
    assert hashlib.sha256(data).hexdigest() == \
        "7615f2794edbfbaa966bcaa02589ef7cfe03f3bb9ff7c3c2b43f838d79d90df8"
    assert len(data) == 1060 and data.count(b"\r\n") == 113


def test_tiny_soccer_via_reader_without_boolean_q():
    """The fixture uses no boolean `?:`, so even the reference engine's stricter rule holds."""
    agents, _, _ = case_paths("tiny_soccer")
    model = compile_ok(agents).model
    read_ic(emit_ic(model), emit_symtab(model), boolean_q=False)


def test_synthetic_behavior(tmp_path):
    """A generated behavior (the benchmark's, smaller) compiles, reads back and loads."""
    import sys

    from golden_cases import REPO
    bench = REPO / "bench"
    sys.path.insert(0, str(bench))
    try:
        from synthetic import generate
    finally:
        sys.path.remove(str(bench))
    agents = generate(tmp_path / "behavior", options=20)
    model = compile_ok(agents).model
    ic, syms = emit_ic(model), emit_symtab(model)
    program = read_ic(ic, syms, boolean_q=False)
    assert len(program.options) == 20
    require_engine()
    (tmp_path / "b.ic").write_bytes(ic.encode("ascii"))
    (tmp_path / "b.syms").write_text(syms)
    run = subprocess.run([str(ENGINE), "--ic", str(tmp_path / "b.ic"), "--ticks", "100", "--summary"],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
