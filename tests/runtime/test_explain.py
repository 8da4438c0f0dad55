"""`xabsl run --explain`: the readable report of a run (legend, changed inputs, state changes per
option, one block per tick that did something new, time in each state)."""
from __future__ import annotations

import io
import re

import pytest

from fixture_paths import TINY_SOCCER, TINY_SOCCER_EXPECTED
from xabsl.cli import main
from xabsl.runtime.explain import run_explained
from xabsl.runtime.trace import ExitStatus

IC = TINY_SOCCER_EXPECTED / "tiny_soccer.ic"

# Outputs that copy every kind of plain input, so the report's input values can be checked
# against what the engine's random host actually gave the behavior.
MIRROR = {
    "mirror_symbols.xabsl": """\
namespace mirror_symbols("Mirror") {
  enum colour { red, green, blue };
  float input sensor.distance [0..500] "mm";
  float input sensor.free "mm";
  bool input sensor.touch;
  enum colour input sensor.colour;
  float output copy.distance;
  float output copy.free;
  bool output copy.touch;
  enum colour output copy.colour;
}
""",
    "mirror.xabsl": """\
option mirror {
  initial state copying {
    decision { stay; }
    action {
      copy.distance = sensor.distance;
      copy.free = sensor.free;
      copy.touch = sensor.touch;
      copy.colour = sensor.colour;
    }
  }
}
""",
    "agents.xabsl": """\
include "mirror_symbols.xabsl";
include "mirror.xabsl";
agent mirror("Mirror", mirror);
""",
}


def explain(ic, ticks=300, seed=1, hold=30, agent=None, syms=None, source=None) -> str:
    out, err = io.StringIO(), io.StringIO()
    status = run_explained(str(ic), syms and str(syms), agent, ticks, seed, hold, out, err, source and str(source))
    assert status == ExitStatus.OK, err.getvalue()
    return out.getvalue()


def blocks(report: str) -> dict[int, str]:
    """The report's tick blocks by tick number."""
    found = re.findall(r"^tick (\d+) \(\d+ ms\)\n((?:  .*\n)*)", report, re.M)
    return {int(t): body for t, body in found}


def test_only_ticks_that_change_something_are_shown():
    report = explain(IC, ticks=500, seed=1, hold=30)
    assert report.splitlines()[2] == "legend"
    reference = [line.split(" | ", 1)[1] for line in
                 (TINY_SOCCER_EXPECTED / "soccer.seed1.hold30.txt").read_text().splitlines()]
    # A tick of the reference trace whose tree, basic behaviors or outputs differ from the tick before.
    changed = [t for t, line in enumerate(reference) if t == 0 or line != reference[t - 1]]
    assert sorted(blocks(report)) == changed
    assert f"500 ticks, {len(changed)} with something new" in report


def test_state_changes_per_option_and_what_triggered_them():
    shown = blocks(explain(IC, ticks=300, seed=1, hold=30))
    assert "  start play_soccer:support\n" in shown[0]
    assert "  start go_to_ball(distance=1000, fast=0):search\n" in shown[0]
    # At tick 30 the referee's phase changes and play_soccer leaves `support` for `wait`.
    assert "game.phase=game.phase.ready (was game.phase.playing)" in shown[30]
    assert "  state play_soccer: support -> wait\n" in shown[30]
    assert "  stop  go_to_ball\n" in shown[30]
    assert "  bb    stand_still()\n" in shown[30]
    assert "motion.type=motion.type.stand (was motion.type.walk)" in shown[30]


def test_with_the_sources_state_changes_name_the_leaf_that_chose_them():
    shown = blocks(explain(IC, ticks=300, seed=1, hold=30, source=TINY_SOCCER / "agents.xabsl"))
    # support -> wait: the common decision's "not playing" (its second if, then); back to support:
    # the else of wait's own tree
    assert "  state play_soccer: support -> wait (leaf cet)\n" in shown[30]
    assert "  state play_soccer: wait -> support (leaf se)\n" in shown[60]
    changes = [line for body in shown.values() for line in body.splitlines() if line.startswith("  state ")]
    assert changes and all(re.search(r" \(leaf [cs][te]*\)$", line) for line in changes)
    # without the sources the report is the same but for the leaves and their legend line
    plain = explain(IC, ticks=300, seed=1, hold=30)
    named = explain(IC, ticks=300, seed=1, hold=30, source=TINY_SOCCER / "agents.xabsl")
    assert re.sub(r" \(leaf \w+\)\n", "\n", named).replace(
        named[named.index("  state ... (leaf L)"):named.index("  args")], "") == plain


def test_sources_of_another_behavior_are_refused(tmp_path, capsys):
    for name, text in MIRROR.items():
        (tmp_path / name).write_text(text)
    other = str(tmp_path / "agents.xabsl")
    assert main(["run", "--ic", str(IC), "--explain", "--source", other]) == ExitStatus.BAD_ARGUMENTS
    assert "does not compile to" in capsys.readouterr().err
    assert main(["run", "--ic", str(IC), "--source", other]) == ExitStatus.BAD_ARGUMENTS
    assert "--source needs --explain" in capsys.readouterr().err


def test_summary_counts_state_changes_and_ticks_per_state():
    report = explain(IC, ticks=300, seed=1, hold=30)
    table = report[report.index("options (state changes"):].splitlines()[1:]
    rows = {line.split()[0]: line.split() for line in table}
    assert set(rows) == {"play_soccer", "go_to_ball"}
    state_lines = sum(body.count("  state play_soccer:") for body in blocks(report).values())
    assert int(rows["play_soccer"][1]) == state_lines
    ticks_in_states = sum(int(n.rstrip(",")) for n in rows["play_soccer"][3::2])
    assert ticks_in_states == 300  # the root option runs every tick


def test_input_values_are_the_ones_the_engine_used(tmp_path):
    for name, text in MIRROR.items():
        (tmp_path / name).write_text(text)
    ic, syms = tmp_path / "mirror.ic", tmp_path / "mirror.syms"
    assert main(["compile", str(tmp_path / "agents.xabsl"), "-o", str(ic), "--symbol-table", str(syms)]) == 0
    shown = blocks(explain(ic, ticks=200, seed=7, hold=20))
    assert sorted(shown) == list(range(0, 200, 20))  # the copies change exactly when the inputs do
    current: dict[str, str] = {}
    for t, body in sorted(shown.items()):
        text = " ".join(body.split())
        for name, value in re.findall(r"([\w.]+)=([^,( ]+)", text):
            current[name] = value
        assert current["copy.distance"] == current["sensor.distance"], t
        assert 0 <= float(current["sensor.distance"]) <= 500
        assert current["copy.free"] == current["sensor.free"], t
        assert current["copy.touch"] == current["sensor.touch"], t
        assert current["copy.colour"] == current["sensor.colour"], t


def test_cli_mode_and_errors(tmp_path, capsys):
    assert main(["run", "--ic", str(IC), "--ticks", "40", "--hold", "30", "--explain"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("xabsl run --explain: agent soccer")
    assert "tick 30 (990 ms)" in out
    assert main(["run", "--ic", str(IC), "--explain", "--agent", "nobody"]) == ExitStatus.UNKNOWN_AGENT
    assert "unknown agent 'nobody'" in capsys.readouterr().err
    assert main(["run", "--ic", str(tmp_path / "missing.ic"), "--explain"]) == ExitStatus.BAD_ARGUMENTS
    with pytest.raises(SystemExit) as exited:
        main(["run", "--ic", str(IC), "--explain", "--summary"])
    assert exited.value.code == 2
    assert "not allowed with" in capsys.readouterr().err
