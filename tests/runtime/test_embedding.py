"""Embedding the engine, as a host program meets it: every missing binding in one load, loading
for the selected agents only, the digest beside the intermediate code, enumerated inputs out of
range, and host mistakes kept apart from behavior errors."""
from __future__ import annotations

import hashlib
import io
import re
import subprocess
from pathlib import Path

from xabsl.cli import main
from xabsl.runtime import Engine
from xabsl.runtime.symbol_table import read_declarations
from xabsl.runtime.trace import ExitStatus, run_trace

ROOT = Path(__file__).resolve().parents[2]
XABSL_RUN = ROOT / "build" / "cpp" / "xabsl-run"
EXAMPLE = ROOT / "examples" / "behaviors" / "soccer" / "agents.xabsl"


def _compile(agents: Path, out: Path) -> tuple[Path, Path]:
    ic, syms = out / "behavior.ic", out / "behavior.syms"
    assert main(["compile", str(agents), "-o", str(ic), "--symbol-table", str(syms)]) == 0
    return ic, syms


def test_one_load_names_every_symbol_and_basic_behavior_the_example_needs(tmp_path):
    ic, syms = _compile(EXAMPLE, tmp_path)
    result = Engine().load(ic.read_text())
    assert not result.ok
    named = " ".join(d.message for d in result.diagnostics)
    used = set(ic.read_text().split())  # declared symbols the code never uses need no binding
    needed = [(kind, name) for kind, name, _, _ in read_declarations(syms.read_text())
              if kind != "enum" and name in used]
    assert len(needed) > 50
    missing = [(kind, name) for kind, name in needed if f"'{name}'" not in named]
    assert missing == []
    # Once per name, each with its position and the option and state that use it.
    assert len({d.message.split(" (first of")[0] for d in result.diagnostics}) == len(result.diagnostics)
    for d in result.diagnostics:
        assert d.origin == "host" and d.line > 0 and "option '" in d.context, d.text


def test_selected_agents_need_only_their_options_bindings():
    two_agents = ("0 0 2 ra 0 rb 0 "
                  "1 s n s 0 1 d x v 1 t s "
                  "1 s n s 0 1 d y v 2 t s "
                  "2 a ra b rb")
    full = Engine()
    full.decimal_output("x")
    assert [d.code for d in full.load(two_agents).diagnostics] == ["unknown-symbol"]

    e = Engine()
    x = e.decimal_output("x")
    result = e.load(two_agents, agents=["a"])
    assert result.ok, result.text()
    e.execute(0)
    assert x.value == 1
    assert not e.select_agent("b")
    assert [d.code for d in e.diagnostics()] == ["agent-not-bound"]
    assert e.host_errors_occurred and not e.errors_occurred


def test_enumerated_input_out_of_range_is_a_message_once_per_value():
    e = Engine()
    e.enumeration("G", ["G.a", "G.b"])
    g = e.enumerated_input("g", "G")
    assert e.load("0 0 1 root 0 1 s n s 0 0 i c i g 0 v G.b t s t s 1 ag root").ok
    g.value = 7
    e.execute(0)
    e.execute(1)
    (d,) = e.diagnostics()
    assert (d.severity, d.code, d.origin) == ("message", "enumerated-value-out-of-range", "host")
    assert "'g' has the value 7" in d.message
    assert not e.errors_occurred


def test_host_mistakes_after_load_are_not_behavior_errors():
    e = Engine()
    assert e.load("0 0 1 root 0 1 s n s 0 0 t s 1 ag root").ok
    e.decimal_output("late")
    assert [d.code for d in e.diagnostics()] == ["register-after-load"]
    assert e.host_errors_occurred and not e.errors_occurred
    e.clear_host_errors()
    assert not e.host_errors_occurred


def test_compile_writes_the_digest_and_both_drivers_refuse_damaged_code(tmp_path):
    ic, syms = _compile(EXAMPLE, tmp_path)
    digest = ic.with_name("behavior.ic.sha256").read_text()
    assert digest == f"{hashlib.sha256(ic.read_bytes()).hexdigest()}  behavior.ic\n"
    assert subprocess.run(["sha256sum", "-c", "behavior.ic.sha256"], cwd=tmp_path,
                          capture_output=True).returncode == 0

    def run_binding() -> tuple[int, str]:
        out, err = io.StringIO(), io.StringIO()
        status = run_trace(str(ic), syms=str(syms), agent="soccer", ticks=5, seed=1, hold=1, summary=True,
                           out=out, err=err)
        return status, err.getvalue()

    def run_driver() -> int:
        return subprocess.run([str(XABSL_RUN), "--ic", str(ic), "--syms", str(syms), "--agent", "soccer",
                               "--ticks", "5", "--summary"], capture_output=True).returncode

    assert run_binding()[0] == ExitStatus.OK and run_driver() == 0
    # A one-bit flip in a decimal constant ("v 3" -> "v 2"): the code still parses and runs.
    text = ic.read_text()
    constant = re.search(r"(?m)^\s*v (\d)", text)
    digit = constant.start(1)
    damaged = text[:digit] + chr(ord(text[digit]) ^ 1) + text[digit + 1:]
    ic.write_text(damaged)
    status, err = run_binding()
    assert status == ExitStatus.LOAD_FAILED and "digest-mismatch" in err
    assert run_driver() == ExitStatus.LOAD_FAILED
    ic.with_name("behavior.ic.sha256").unlink()
    assert run_binding()[0] == ExitStatus.OK and run_driver() == 0  # only the digest caught it
