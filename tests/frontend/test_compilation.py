"""Whole compilations: includes, encodings, descriptions and the reference's crash cases (spec 2, 7.4)."""
from __future__ import annotations

from pathlib import Path

import pytest

from fixture_paths import TINY_SOCCER as FIXTURE
from xabsl.compiler import compile_project
from xabsl.compiler import model as M

from .project_builder import AGENTS, option_with, write_project

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "examples" / "behaviors" / "soccer" / "agents.xabsl"


@pytest.mark.parametrize("root", [FIXTURE / "agents.xabsl", EXAMPLE], ids=["tiny_soccer", "example"])
def test_bundled_behaviors_check_clean(root):
    result = compile_project(root)
    assert result.diagnostics == ()
    assert result.model.agents and all(a.root is not None for a in result.model.agents)


def test_example_is_a_real_behavior():
    result = compile_project(EXAMPLE)
    model = result.model
    assert {a.name for a in model.agents} == {"soccer", "passing_challenge"}
    assert len(model.options) >= 20
    assert all(o.description for o in model.options.values())
    states = [s for o in model.options.values() for s in o.states]
    assert any(s.capacity == "1" for s in states)
    assert any(s.is_target for s in states)
    assert any(o.common_decision is not None for o in model.options.values())
    assert any(o.params for o in model.options.values())


def test_same_file_by_two_paths_is_one_file(tmp_path):
    agents = AGENTS.replace('include "syms.xabsl";', 'include "syms.xabsl";\ninclude "sub/../syms.xabsl";')
    # an option file that includes the symbols again, relative to its own directory
    files = {"agents.xabsl": agents.replace('include "o2.xabsl";', 'include "sub/o2.xabsl";'),
             "sub/o2.xabsl": 'include "../syms.xabsl";\n' + open_o2()}
    root = write_project(tmp_path, files=files)
    (tmp_path / "o2.xabsl").unlink()
    result = compile_project(root)
    assert not result.has_errors, result.diagnostics
    assert sum(1 for f in result.model.files if f.name == "syms.xabsl") == 1


def open_o2():
    from .project_builder import O2
    return O2


def test_include_cycle_is_reported_and_cut(tmp_path):
    files = {"o2.xabsl": 'include "agents.xabsl";\n' + open_o2()}
    root = write_project(tmp_path, files=files)
    result = compile_project(root)
    [cycle] = [d for d in result.diagnostics if d.code == "XB110"]
    assert "agents.xabsl -> o2.xabsl -> agents.xabsl" in cycle.message
    assert not result.has_errors


def test_latin1_and_utf8_comments(tmp_path):
    root = write_project(tmp_path)
    o = tmp_path / "o.xabsl"
    o.write_bytes(b"/** Gr\xfc\xdfe aus K\xf6ln */\n" + o.read_bytes())
    o2 = tmp_path / "o2.xabsl"
    o2.write_bytes("/** Größe */\n".encode() + o2.read_bytes())
    result = compile_project(root)
    assert not result.has_errors
    assert result.model.options["o"].description == "Grüße aus Köln"
    assert result.model.options["o2"].description == "Größe"


def test_crlf_sources(tmp_path):
    root = write_project(tmp_path, option_with(action="fo = nope;"))
    o = tmp_path / "o.xabsl"
    o.write_bytes(o.read_bytes().replace(b"\n", b"\r\n"))
    [d] = compile_project(root).diagnostics
    assert (d.code, d.span.line, d.span.col) == ("X5552", 6, 12)


def test_file_with_only_includes_is_accepted(tmp_path):
    agents = AGENTS.replace('include "syms.xabsl";', 'include "more.xabsl";')
    root = write_project(tmp_path, files={"agents.xabsl": agents, "more.xabsl": 'include "syms.xabsl";\n'})
    assert not compile_project(root).has_errors


def test_two_agents_files_are_an_error(tmp_path):
    agents = AGENTS.replace('include "o2.xabsl";', 'include "o2.xabsl";\ninclude "second.xabsl";')
    root = write_project(tmp_path, files={"agents.xabsl": agents, "second.xabsl": 'agent other("Other", o2);\n'})
    codes = [d.code for d in compile_project(root).diagnostics]
    assert "XB109" in codes


def test_conditional_as_left_operand_of_enum_comparison(tmp_path):
    root = write_project(tmp_path, option_with(action="bo = (b ? ci : co) == red;"))
    result = compile_project(root)
    assert not result.has_errors, result.diagnostics
    [assign] = [a for a in result.model.options["o"].states[0].actions if isinstance(a, M.Assign)]
    assert isinstance(assign.value, M.Comparison) and assign.value.enumerated


def test_descriptions_of_conditions(tmp_path):
    decision = ("/** first */ if (b) goto a; /** replaced */ else /** second */ if (f > 1) goto a; "
                "/** dropped */ else stay;")
    root = write_project(tmp_path, option_with(decision=decision))
    result = compile_project(root)
    assert not result.has_errors
    tree = result.model.options["o"].states[0].decision
    assert tree.description == "first"
    assert tree.orelse.description == "replaced"


def test_header_fields(tmp_path):
    agents = "/***\n * Title: My Team \n * Platform: Nao\nSoftware-Environment: ours\ntitle: ignored\n*/\n" + AGENTS
    result = compile_project(write_project(tmp_path, files={"agents.xabsl": agents}))
    m = result.model
    assert (m.title, m.platform, m.software_environment) == ("My Team", "Nao", "ours")


def test_doc_comment_opener_trap(tmp_path):
    # `/**/` opens a doc comment that runs to the next `*/`, swallowing the action block here
    text = "option o {\n  initial state a {\n    /**/ action { o2(); } /* x */\n  }\n}\n"
    result = compile_project(write_project(tmp_path, text))
    assert any(d.code == "X2537" and d.span.line == 3 for d in result.diagnostics)


def test_recovery_reports_errors_in_several_states(tmp_path):
    text = ("option o {\n  initial state a {\n    action { o2(); fo = ; }\n  }\n"
            "  state b {\n    action { bo = (; }\n  }\n  state c {\n    action { fo = 1 }\n  }\n}\n")
    result = compile_project(write_project(tmp_path, text))
    syntax = [d.span.line for d in result.diagnostics if d.code == "X2537"]
    assert syntax == [3, 6, 9]
    assert [s.name for s in result.model.options["o"].states] == ["a", "b", "c"]


def test_call_cycle_reachable_from_agent_is_an_error(tmp_path):
    o2 = "option o2 {\n  float @p;\n  initial state a {\n    action { o(); }\n  }\n}\n"
    result = compile_project(write_project(tmp_path, files={"o2.xabsl": o2}))
    [cycle] = [d for d in result.diagnostics if d.code == "XB108"]
    assert cycle.is_error and "o -> o2 -> o" in cycle.message


def test_unreachable_state_and_dead_branch_warnings(tmp_path):
    decision = "if (true) stay; else goto a;"
    extra = "  state lonely {\n    action { }\n  }\n"
    result = compile_project(write_project(tmp_path, option_with(decision=decision, extra_states=extra)))
    codes = sorted(d.code for d in result.diagnostics)
    assert codes == ["XB204", "XB206"]
    assert all(not d.is_error for d in result.diagnostics)


def test_repeated_condition_is_a_dead_branch(tmp_path):
    decision = "if (b) goto a; else if (f > 2) stay; else if (b) goto a; else stay;"
    result = compile_project(write_project(tmp_path, option_with(decision=decision)))
    [dead] = result.diagnostics
    text = (tmp_path / "o.xabsl").read_text()
    assert dead.code == "XB206" and dead.span.start == text.index("if (b) goto a; else stay") + len("if (")


def test_model_resolves_references(tmp_path):
    root = write_project(tmp_path, option_with(action="fo = fn(a = @p, c = f) * 2; co = b ? red : green;",
                                               params="  float @p;\n"))
    result = compile_project(root)
    assert not result.has_errors, result.diagnostics
    state = result.model.options["o"].states[0]
    call, fo, co = state.actions
    assert isinstance(call, M.OptionCall) and call.option is result.model.options["o2"].header
    assert result.model.option_of(call) is result.model.options["o2"]
    assert isinstance(fo.value, M.Arithmetic) and isinstance(fo.value.left, M.InputRef)
    assert [a.param.qualified for a in fo.value.left.args] == ["fn.a", "fn.c"]
    assert isinstance(fo.value.left.args[0].value, M.ParameterRef)
    assert co.value.type.enum_name == "color" and isinstance(co.value.then, M.ElementRef)


def test_two_broken_conditions_are_not_a_repeated_condition(tmp_path):
    decision = "if (nope1) goto a; else if (nope2) stay; else stay;"
    result = compile_project(write_project(tmp_path, option_with(decision=decision)))
    assert sorted(d.code for d in result.diagnostics) == ["X5552", "X5552"]
