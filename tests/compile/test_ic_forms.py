"""IC forms taken directly from the spec text (not from our goldens): number formatting (1.3),
the verified fragments of section 13.3, and the canonical forms of language spec 5.7."""
from __future__ import annotations

import pytest

from golden_cases import case_paths, compile_ok
from xabsl.compiler.backends.ic import emit_ic, format_decimal


@pytest.mark.parametrize("value, text", [
    (0.5, "0.5"), (2.50, "2.5"), (0.0001, "0.0001"), (0.00001, "1.0e-05"),
    (0.000123, "0.000123"), (0.333333333333333333, "0.333333333333333"),
    (123456789.123456789, "123456789.123457"), (1000000.0, "1000000"),
    (12345678901234567890.0, "12345678901234567168"), (5.0, "5"), (-0.0, "0"), (-2.5, "-2.5"),
    (0.1, "0.1"), (1e-7, "1.0e-07"),
    # 15 integral digits: %#.15g ends in "." and is redone with %#.14e
    (123456789012345.5, "1.23456789012346e+14"), (99999999999999.95, "1.0e+14"),
    (1234567890123456.5, "1.23456789012346e+15"),
])
def test_format_decimal(value, text):
    assert format_decimal(value) == text


def test_mantissa_ending_in_point_is_reformatted():
    # %#.15g of 999999999999999.9 is "1000000000000000." (ends in "."): Ruby 1.8 switches to %e.
    assert format_decimal(999999999999999.9) == "1.0e+15"


def _flat(case: str) -> str:
    """The IC as one line: lines joined by single spaces (enum values keep their own space)."""
    agents, _, _ = case_paths(case)
    return " ".join(emit_ic(compile_ok(agents).model).split("\r\n"))


def test_spec_13_3_fragments():
    flat = _flat("spec_fragments")
    text = emit_ic(compile_ok(case_paths("spec_fragments")[0]).model)
    assert "\r\n4\r\ns1 n\r\ns2 c 2\r\ns3 s 0\r\ns4 s 3\r\n" in text
    assert ("i | 3 x c o example.mode v example.mode.approach  & 2 ! c o example.mode "
            "v example.mode.done  i example.ball_seen 0 ") in flat
    assert ("+ + + - - v 0 o example.speed v -2.5 v 0.1 * v 1 v 1000000 v 1.0e-05") in flat
    assert ("o t2_child 3 d t2_child.a v 5 e example.mode t2_child.m v example.mode.done  "
            "b t2_child.b v true") in flat


def test_canonical_forms():
    flat = _flat("constructs")
    # 1 + 2 - 3 * 4 / 5 % 6: strictly binary, left-associative, `/` as `d`
    assert "d cover.speed - + v 1 v 2 % d * v 3 v 4 v 5 v 6 " in flat
    # folded literals (also `- -2` and `-(3)`), `0 - x` for other operands, constants as written
    assert ("d cover.speed - + + + + - v -2.5 v -2.5 v 2 v -3 - v 0 i cover.x 0 "
            "- v 0 p Cover_Expr.a - v 0 c -5 ") in flat
    assert "- + c -5 * c 3.50 c 5. c 1000000 " in flat
    # && / || merged through parentheses, && under || kept apart, ! over a merged ||
    assert ("i | 4 & 4 i cover.flag 0 i cover.other 0 p Cover_Expr.flag > i cover.x 0 v 0 "
            "i cover.flag 0 i cover.other 0 ! | 2 < i cover.x 0 v 1 g i cover.y 0 v 2 ") in flat
    # every comparison code
    assert "| 6 = i cover.x 0 v 1 n i cover.x 0 v 2 < i cover.x 0 v 3 l i cover.x 0 v 4 > " in flat
    # enumerated == / != with symbols, input functions and qualified elements
    assert ("& 3 c i cover.mode_in 0 o cover.mode_out ! c o cover.mode_out v cover.mode.idle  "
            "! c i cover.pick 0 v cover.side.right  ") in flat
    # conditionals of all three types (the boolean one is our engine's extension)
    assert "d cover.speed q i cover.flag 0 i cover.x 0 q i cover.other 0 v 1 v -1 " in flat
    assert "b cover.was q i cover.flag 0 i cover.other 0 p Cover_Expr.flag " in flat
    assert "e cover.mode_out q i cover.flag 0 v cover.mode.run  i cover.mode_in 0 " in flat
    # built-ins
    assert "d Beta.x + + + s t o Beta.x o cover.speed " in flat
    assert "i x t queue i t t together t running " in flat


def test_common_decision_and_action_in_every_state():
    text = emit_ic(compile_ok(case_paths("constructs")[0]).model)
    common = "i\r\nc\r\ni cover.mode_in\r\n0\r\nv cover.mode.stop \r\nt stopped\r\n"
    assert text.count(common) == 5
    assert text.count("b cover.led\r\ni cover.flag\r\n0\r\na cover_idle\r\n0\r\n") == 5
    # a state without decision block: the common chain, then stay
    assert "i cover.flag\r\n0\r\nt waiting\r\nt queue\r\n" in text


def test_option_and_behavior_of_the_same_name():
    flat = _flat("constructs")
    assert "o twin 4 d twin.p v -1.5 b twin.b i cover.flag 0 e cover.mode twin.m" in flat
    assert "a twin 1 d twin.p v 2 " in flat


def test_sorting_is_case_insensitive():
    text = emit_ic(compile_ok(case_paths("constructs")[0]).model)
    head = text.split("\r\n")[:14]
    assert head[2:5] == ["2", "alpha.phase 3 alpha.phase.one alpha.phase.two alpha.phase.three",
                         "Zeta.level 2 Zeta.level.low Zeta.level.high"]
    assert head[5:10] == ["4", "e alpha.phase alpha.m", "d Beta.x", "b cover.was",
                          "e Zeta.level zeta.current"]
    assert [line.split(" ")[0] for line in head[11:14]] == ["3", "Cover_Expr", "cover_root"]


def test_empty_title_keeps_the_trailing_space():
    text = emit_ic(compile_ok(case_paths("untitled")[0]).model)
    assert text.startswith("// Intermediate code for the agents of \r\n\r\n0\r\n0\r\n\r\n")
    assert text.endswith("\r\n\r\n\r\n1\r\nlonely lonely\r\n")


def test_boolean_conditional_is_reported():
    from xabsl.diagnostics import BOOLEAN_CONDITIONAL

    result = compile_ok(case_paths("constructs")[0])
    diagnostics = list(result.diagnostics)
    emit_ic(result.model, diagnostics)
    reported = [d for d in diagnostics if d.code == BOOLEAN_CONDITIONAL]
    assert len(reported) == 1 and not reported[0].is_error
    # Without a front-end report, the back end says it itself, once per expression.
    own: list = []
    emit_ic(result.model, own)
    assert [d.code for d in own] == [BOOLEAN_CONDITIONAL]
    assert "q" in own[0].message


# Spec 1.3: Ruby 1.8's 15-digit algorithm and the shortest round-trip form agree for every
# literal with at most 15 significant digits and a decimal exponent in [-4, 14]. Python's repr
# is the shortest round-trip form, so it serves as an independent oracle there.
from hypothesis import assume, given, strategies as st  # noqa: E402


@given(st.integers(min_value=1, max_value=10**15 - 1), st.integers(min_value=1, max_value=18))
def test_format_decimal_agrees_with_shortest_form(mantissa, scale):
    x = float(f"{mantissa}e-{scale}")
    # outside the range the statement covers: rejected (too many rejections fail the test), not passed
    assume(x != int(x) and 1e-4 <= x < 1e15 and len(str(mantissa).strip("0")) <= 15)
    assert format_decimal(x) == repr(x)
    assert format_decimal(-x) == repr(-x)
