"""One failing snippet per diagnostic code (language spec 7.2 and 7.5), asserting code, line and column."""
from __future__ import annotations

from pathlib import Path

import pytest

from xabsl.compiler import compile_project

from .project_builder import AGENTS, O2, SYMBOLS, option_with, write_project


def _position(text: str, marker: str, occurrence: int = 1) -> tuple[int, int]:
    index = -1
    for _ in range(occurrence):
        index = text.index(marker, index + 1)
    line = text.count("\n", 0, index) + 1
    col = index - (text.rfind("\n", 0, index) + 1) + 1
    return line, col


def _assert_reports(tmp_path: Path, files: dict[str, str], code: str, file: str, marker: str | None,
                    occurrence: int = 1, severity: str = "error"):
    root = write_project(tmp_path, files=files)
    result = compile_project(root)
    found = [d for d in result.diagnostics if d.code == code]
    assert found, f"expected {code}, got " + "; ".join(f"{d.code} {d.message}" for d in result.diagnostics)
    if marker is None:
        assert any(d.path and Path(d.path).name == file for d in found)
        return found
    text = (tmp_path / file).read_text()
    if marker == "LAST}":
        index = text.rindex("}")
        line, col = text.count("\n", 0, index) + 1, index - (text.rfind("\n", 0, index) + 1) + 1
    else:
        line, col = _position(text, marker, occurrence)
    positions = [(d.span.file.name, d.span.line, d.span.col, d.severity.value) for d in found if d.span]
    assert (file, line, col, severity) in positions, positions
    return found


# (action snippet, code, marker of the reported token, occurrence of the marker in o.xabsl)
ACTION_CASES = [
    ("fo = state_time-1;", "X5552", "state_time", 1),
    ("fo = b ? 1 : b ? 2 : 3;", "X2537", "? 2", 1),
    ("bo = 1 < 2 < 3;", "X2537", "< 3", 1),
    ("bo = b == b;", "X5525", "==", 1),
    ("bo = b == b;", "X5732", "b ==", 1),
    ("bo = !b == b;", "X5525", "==", 1),
    ("bo = red == ci;", "X5552", "red", 1),
    ("bo = ci < red;", "X5552", "red", 1),
    ("bo = ci < red;", "X5525", "<", 1),
    ("bo = ci == si;", "X5255", "==", 1),
    ("co = round;", "X5552", "round", 1),
    ("co = si;", "X5255", "si", 1),
    ("fo = ci;", "X5732", "ci", 1),
    ("fo = b ? 1 : true;", "X5732", "true", 1),
    ("f = 1;", "X5552", "f = 1", 1),
    ("fo = fn(a = 1, a = 2);", "X3725", "a = 2", 1),
    ("fo = fn(z = 1);", "X5552", "z = 1", 1),
    ("fo = @p;", "X5552", "@p", 1),
    ("o2(@p = 1);", "X5552", "@p", 1),
    ("nope();", "X5552", "nope", 1),
    ("bb option();", "X5552", "bb", 1),
    ("/** d */ fo = 1;", "X2537", "/** d */", 1),
    ("fo = 1 + true;", "X5525", "+", 1),
    ("bo = b && 1;", "X5732", "1;", 1),
    ("bo = !1;", "X5732", "1;", 1),
    ("fo = -b;", "X5732", "b;", 1),
    ("fo = 1 ? 2 : 3;", "X5732", "1 ?", 1),
    ("co = b ? red : round;", "X5552", "round", 1),
    ("fo = co;", "X5732", "co;", 1),
    ("bb(x = true);", "X5732", "true", 1),
    ("bb(y = 1);", "X5552", "y = 1", 1),
    ("fo = fo2;", "X5552", "fo2", 1),
    ("bo = ci == 1;", "X5525", "==", 1),
    ("fo = fn(a = red);", "X5552", "red", 1),
]


@pytest.mark.parametrize("snippet,code,marker,occurrence", ACTION_CASES, ids=[f"{c[1]}:{c[0]}" for c in ACTION_CASES])
def test_action_snippet(tmp_path, snippet, code, marker, occurrence):
    _assert_reports(tmp_path, {"o.xabsl": option_with(action=snippet)}, code, "o.xabsl", marker, occurrence)


def test_at_parameter_of_own_option_in_call_is_wrong_owner(tmp_path):
    option = option_with(action="o2(@p = 1);", params="  float @p;\n")
    _assert_reports(tmp_path, {"o.xabsl": option}, "X5255", "o.xabsl", "@p = 1")


DECISION_CASES = [
    ("if (b) goto a;", "X2537", "}", 1),
    ("else goto a;", "X7352", "else", 1),
    ("if (f) goto a; else stay;", "X5732", "f)", 1),
    ("goto zz;", "X5552", "zz", 1),
    ("if (b) { goto a; } else { if (ci == red) stay; else goto nowhere; }", "X5552", "nowhere", 1),
]


@pytest.mark.parametrize("decision,code,marker,occurrence", DECISION_CASES, ids=[c[0] for c in DECISION_CASES])
def test_decision_snippet(tmp_path, decision, code, marker, occurrence):
    _assert_reports(tmp_path, {"o.xabsl": option_with(decision=decision)}, code, "o.xabsl", marker, occurrence)


def _option(body: str, params: str = "") -> str:
    return f"option o {{\n{params}{body}}}\n"


STATE = "  initial state a {\n    action { o2(); }\n  }\n"

OPTION_CASES = [
    ("doc comment before state", _option("  /** d */ initial state a {\n    action { o2(); }\n  }\n"), "X2537", "/** d */"),
    ("doc comment swallows", _option("  initial state a {\n    /**/ action { } /* x */\n  }\n"), "X2537", "/**/"),
    ("state without action", _option("  initial state a {\n    decision { stay; }\n  }\n"), "X2537", "}\n}"),
    ("capacity without number", _option("  initial state a capacity {\n    action { o2(); }\n  }\n"), "X2537", "{"),
    ("two initial states", _option(STATE + "  initial state b {\n    action { }\n  }\n"), "X5327", "initial state b"),
    ("no initial state", _option("  state a {\n    action { o2(); }\n  }\n"), "X5273", "o {"),
    ("duplicate state", _option(STATE + "  state a {\n    action { }\n  }\n"), "X5372", "a {\n    action { }"),
    ("capacity not an integer", _option("  initial state a capacity 2.5 {\n    action { o2(); }\n  }\n"), "XB106", "2.5"),
    ("stay in common decision", _option("  common decision {\n    if (b) stay;\n  }\n" + STATE), "XB107", "stay"),
    ("parameter without @", _option(STATE, params="  float p;\n"), "XB105", "p;"),
    ("common decision without block", _option("  common decision\n" + STATE), "X2537", "initial"),
    ("common decision with final else", _option("  common decision {\n    if (b) goto a; else goto a;\n  }\n" + STATE),
     "X2537", "goto a;\n  }"),
    ("common action before common decision",
     _option("  common action { }\n  common decision {\n    if (b) goto a;\n  }\n" + STATE), "X2537", "common decision"),
    ("unterminated file", "option o {\n  initial state a {\n    action { o2(); }\n  }\n", "X2555", None),
]


@pytest.mark.parametrize("name,text,code,marker", OPTION_CASES, ids=[c[0] for c in OPTION_CASES])
def test_option_structure(tmp_path, name, text, code, marker):
    if code == "X2537" and marker == "{":
        marker = "{\n    action"
    if marker is None:
        root = write_project(tmp_path, files={"o.xabsl": text})
        diags = compile_project(root).diagnostics
        assert any(d.code == code and d.span.file.name == "o.xabsl" for d in diags), diags
        return
    _assert_reports(tmp_path, {"o.xabsl": text}, code, "o.xabsl", marker)


def test_leading_else_expected_is_a_warning(tmp_path):
    text = _option("  common decision {\n    if (b) goto a;\n  }\n"
                   "  initial state a {\n    decision { stay; }\n    action { o2(); }\n  }\n")
    _assert_reports(tmp_path, {"o.xabsl": text}, "X7325", "o.xabsl", "decision { stay", severity="warning")


def _symbols(members: str) -> str:
    return SYMBOLS.replace("}\n", members + "}\n", 1) if False else SYMBOLS[:-2] + members + "}\n"


SYMBOL_CASES = [
    ("enum trailing comma", "  enum e { x, y, };\n", "X2537", "};\n}"),
    ("enum without name", "  {x, y};\n", "XB102", "{x"),
    ("float enumeration", "  float { x, y };\n", "XB102", "float {"),
    ("input enumeration", "  enum e input { x };\n", "XB102", "input {"),
    ("parameters with commas", "  float input g (float a, float b);\n", "X2537", ", float b"),
    ("bool constant", "  bool const k = 1;\n", "X2537", "const k"),
    ("constant expression", "  const k = 1 + 2;\n", "X2537", "+"),
    ("range on boolean", "  bool input q [0..1];\n", "XB101", "[0..1]"),
    ("measure on enum", '  enum color input q2 "mm";\n', "XB101", '"mm"'),
    ("range on boolean parameter", "  float input g2 (bool z [0..1];);\n", "XB101", "[0..1]"),
    ("parameters on output", "  float output g3 (float a;);\n", "XB103", "g3"),
    ("duplicate input symbol", "  float input f;\n", "X5372", "f;\n}"),
    ("duplicate element", "  enum e2 { x, x };\n", "X5372", "x }"),
    ("unknown enumeration", "  enum colour input q4;\n", "X5552", "colour"),
    ("at in symbol name", "  float input @q5;\n", "XB104", "@q5"),
    ("behavior in symbol namespace", "  behavior bb2 { }\n", "X3527", "bb2"),
    ("doc comment before closing brace", "  /** d */\n", "X2537", "LAST}"),
    ("function keyword", "  function x;\n", "X2537", "function"),
]


@pytest.mark.parametrize("name,members,code,marker", SYMBOL_CASES, ids=[c[0] for c in SYMBOL_CASES])
def test_symbol_declarations(tmp_path, name, members, code, marker):
    _assert_reports(tmp_path, {"syms.xabsl": _symbols(members)}, code, "syms.xabsl", marker)


def test_missing_kind_is_a_warning_and_an_input(tmp_path):
    root = write_project(tmp_path, files={"syms.xabsl": _symbols("  float q6;\n"),
                                          "o.xabsl": option_with(action="fo = q6;")})
    result = compile_project(root)
    assert [d.code for d in result.diagnostics] == ["XB201"]
    assert any(s.name == "q6" for s in result.model.input_symbols)


def test_behavior_with_semicolon(tmp_path):
    text = 'namespace behaviors("Behaviors") {\n  behavior bb { float x; }\n  behavior x { };\n}\n'
    _assert_reports(tmp_path, {"behaviors.xabsl": text}, "X2537", "behaviors.xabsl", ";\n}")


def test_empty_namespace_warns(tmp_path):
    text = 'namespace empty("Nothing") {\n}\n'
    agents = AGENTS.replace('include "o.xabsl";', 'include "o.xabsl";\ninclude "empty.xabsl";')
    _assert_reports(tmp_path, {"empty.xabsl": text, "agents.xabsl": agents}, "X3572", "empty.xabsl", "empty",
                    severity="warning")


def test_include_wrong_extension(tmp_path):
    agents = 'include "x.txt";\n' + AGENTS
    _assert_reports(tmp_path, {"agents.xabsl": agents}, "X7253", "agents.xabsl", '"x.txt"')


def test_include_twice(tmp_path):
    agents = 'include "syms.xabsl";\n' + AGENTS
    _assert_reports(tmp_path, {"agents.xabsl": agents}, "X9001", "agents.xabsl", 'include "syms.xabsl"', 2)


def test_include_not_found(tmp_path):
    agents = 'include "missing.xabsl";\n' + AGENTS
    _assert_reports(tmp_path, {"agents.xabsl": agents}, "X2375", "agents.xabsl", '"missing.xabsl"')


def test_unknown_root_option(tmp_path):
    agents = AGENTS + 'agent a("A", nope);\n'
    found = _assert_reports(tmp_path, {"agents.xabsl": agents}, "X5552", "agents.xabsl", "nope")
    assert found[0].message.startswith("unknown option")


def test_duplicate_agent(tmp_path):
    agents = AGENTS + 'agent main("Again", o);\n'
    _assert_reports(tmp_path, {"agents.xabsl": agents}, "X5372", "agents.xabsl", "main", 2)


def test_ambiguous_call(tmp_path):
    behaviors = 'namespace behaviors("Behaviors") {\n  behavior bb { float x; }\n  behavior o2 { }\n}\n'
    _assert_reports(tmp_path, {"behaviors.xabsl": behaviors}, "X5723", "o.xabsl", "o2")


def test_ambiguous_symbol_twin(tmp_path):
    syms = _symbols("  bool input f;\n")
    files = {"syms.xabsl": syms, "o.xabsl": option_with(action="fo = f;")}
    _assert_reports(tmp_path, files, "X5723", "o.xabsl", "f;")
    _assert_reports(tmp_path, files, "XB203", "syms.xabsl", "f;\n}", severity="warning")


def test_last_line_comment_without_newline_is_accepted(tmp_path):
    root = write_project(tmp_path, files={"o2.xabsl": O2 + "// the end"})
    assert not compile_project(root).has_errors


def test_header_comment_only_first(tmp_path):
    text = O2.replace("option o2 {", "/*** Title: x */\noption o2 {") .replace("initial", "/*** no */ initial")
    _assert_reports(tmp_path, {"o2.xabsl": text}, "X2537", "o2.xabsl", "/*** no */")


LEXICAL_CASES = [
    ("illegal character", "fo = 1 & 2;", "X2573", "&"),
    ("comment end without start", "fo = 1; */", "X3257", "*/"),
    ("number with leading dot", "fo = .5;", "X2573", ".5"),
]


@pytest.mark.parametrize("name,snippet,code,marker", LEXICAL_CASES, ids=[c[0] for c in LEXICAL_CASES])
def test_lexical(tmp_path, name, snippet, code, marker):
    _assert_reports(tmp_path, {"o.xabsl": option_with(action=snippet)}, code, "o.xabsl", marker)


def test_unterminated_comment(tmp_path):
    _assert_reports(tmp_path, {"o.xabsl": option_with(action="/* never closed")}, "X3275", "o.xabsl", "/*")


def test_long_name_warns(tmp_path):
    long = "x" * 100
    _assert_reports(tmp_path, {"syms.xabsl": _symbols(f"  float input {long};\n")}, "XB212", "syms.xabsl", long,
                    severity="warning")


def test_precise_literal_warns(tmp_path):
    _assert_reports(tmp_path, {"o.xabsl": option_with(action="fo = 0.1234567890123456;")}, "XB213", "o.xabsl",
                    "0.1234567890123456", severity="warning")


def test_options_differing_only_in_case(tmp_path):
    agents = AGENTS.replace('include "o2.xabsl";', 'include "o2.xabsl";\ninclude "O2x.xabsl";')
    other = "option O2 {\n  initial state a {\n    action { }\n  }\n}\n"
    _assert_reports(tmp_path, {"agents.xabsl": agents, "O2x.xabsl": other}, "XB214", "O2x.xabsl", "O2")


def test_input_function_in_its_own_later_parameter_warns(tmp_path):
    # `c` is evaluated after `a`: the inner call overwrites `a` before the outer call reads it.
    found = _assert_reports(tmp_path, {"o.xabsl": option_with(action="fo = fn(a = 1, c = fn(a = 2, c = 3));")},
                            "XB215", "o.xabsl", "fn(a = 2", severity="warning")
    assert "`a`" in found[0].message


def test_input_function_in_its_first_parameter_is_fine(tmp_path):
    root = write_project(tmp_path, files={"o.xabsl": option_with(action="fo = fn(a = fn(a = 2, c = 3), c = 1);")})
    assert not [d for d in compile_project(root).diagnostics if d.code == "XB215"]
