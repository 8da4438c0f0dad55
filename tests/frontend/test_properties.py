"""Property tests: generated valid programs check clean; mutated programs only ever yield diagnostics."""
from __future__ import annotations

import re

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fixture_paths import TINY_SOCCER as FIXTURE
from xabsl.compiler import compile_project
from xabsl.compiler.workspace import Workspace
from xabsl.lang import Queries

from .project_builder import write_project


# ---- generated valid programs ------------------------------------------------------------------
# Types follow the context of project_builder.SYMBOLS: b (bool input), f (float input),
# fn(a, c) (float function), fo / bo / co (outputs), ci (enum color input), @p / @q parameters.

def decimal(depth):
    leaves = st.sampled_from(["f", "fo", "@p", "state_time", "option_time", "1", "2.5", "fn(a = 1)", "fn()", "fn"])
    if depth <= 0:
        return leaves
    sub = decimal(depth - 1)
    return st.one_of(
        leaves,
        st.tuples(sub, st.sampled_from(["+", "-", "*", "/", "%"]), sub).map(lambda t: f"({t[0]} {t[1]} {t[2]})"),
        sub.map(lambda x: f"-{x}"),
        st.tuples(boolean(depth - 1), sub, sub).map(lambda t: f"({t[0]} ? {t[1]} : {t[2]})"),
        st.tuples(sub, sub).map(lambda t: f"fn(c = {t[0]}, a = {t[1]},)"),
    )


def color(depth):
    leaves = st.sampled_from(["red", "green", "color.red", "ci", "co"])
    if depth <= 0:
        return leaves
    return st.one_of(leaves, st.tuples(boolean(depth - 1), color(depth - 1), color(depth - 1)).map(
        lambda t: f"({t[0]} ? {t[1]} : {t[2]})"))


def boolean(depth):
    leaves = st.sampled_from(["b", "bo", "true", "false", "action_done", "@q"])
    if depth <= 0:
        return leaves
    sub = boolean(depth - 1)
    dec = decimal(depth - 1)
    return st.one_of(
        leaves,
        st.tuples(sub, st.sampled_from(["&&", "||"]), sub).map(lambda t: f"({t[0]} {t[1]} {t[2]})"),
        sub.map(lambda x: f"!{x}"),
        st.tuples(dec, st.sampled_from(["<", "<=", ">", ">=", "==", "!="]), dec).map(lambda t: f"({t[0]} {t[1]} {t[2]})"),
        st.tuples(st.sampled_from(["ci", "co"]), st.sampled_from(["==", "!="]), color(depth - 1)).map(
            lambda t: f"({t[0]} {t[1]} {t[2]})"),
    )


STATES = ["a", "s1", "s2", "s3"]


def tree(depth):
    leaf = st.one_of(st.just("stay;"), st.sampled_from(STATES).map(lambda s: f"goto {s};"))
    if depth <= 0:
        return leaf
    return st.one_of(leaf, st.tuples(boolean(2), tree(depth - 1), tree(depth - 1)).map(
        lambda t: f"if ({t[0]}) {{ {t[1]} }} else {t[2]}"))


action = st.one_of(
    decimal(2).map(lambda e: f"fo = {e};"),
    boolean(2).map(lambda e: f"bo = {e};"),
    color(2).map(lambda e: f"co = {e};"),
    decimal(1).map(lambda e: f"bb(x = {e});"),
)


@st.composite
def option_source(draw):
    states = []
    for i, name in enumerate(STATES):
        decision = draw(tree(2))
        actions = " ".join(draw(st.lists(action, max_size=3)))
        # a fixed chain a -> s1 -> s2 -> s3 keeps every state reachable
        nxt = STATES[(i + 1) % len(STATES)]
        initial = "initial " if i == 0 else ""
        states.append(f"  {initial}state {name} {{\n    decision {{ if (state_time > 10) goto {nxt}; else {decision} }}\n"
                      f"    action {{ o2(p = 1); {actions} }}\n  }}\n")
    return "option o {\n  float @p;\n  bool @q;\n" + "".join(states) + "}\n"


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                   HealthCheck.too_slow])
@given(source=option_source())
def test_generated_programs_check_clean(tmp_path, source):
    root = write_project(tmp_path, files={"o.xabsl": source})
    result = compile_project(root)
    errors = [f"{d.code} {d.span.line if d.span else ''}:{d.span.col if d.span else ''} {d.message}"
              for d in result.diagnostics if d.is_error]
    assert not errors, (errors, source)
    assert [s.name for s in result.model.options["o"].states] == STATES


# ---- mutated programs --------------------------------------------------------------------------

TEXTS = {p: p.read_text() for p in sorted(FIXTURE.rglob("*.xabsl"))}
TOKEN = re.compile(r"/\*.*?\*/|//[^\n]*|\"[^\"]*\"|\[[^\]]*\]|[A-Za-z_@][A-Za-z0-9_.]*|\d+(?:\.\d*)?|&&|\|\||[<>=!]=|\S",
                   re.S)


@st.composite
def mutation(draw):
    path = draw(st.sampled_from(sorted(TEXTS)))
    text = TEXTS[path]
    tokens = [(m.start(), m.end()) for m in TOKEN.finditer(text)]
    kind = draw(st.sampled_from(["delete", "swap", "duplicate", "bytes", "truncate"]))
    i = draw(st.integers(0, len(tokens) - 2))
    (s1, e1), (s2, e2) = tokens[i], tokens[i + 1]
    if kind == "delete":
        text = text[:s1] + text[e1:]
    elif kind == "swap":
        text = text[:s1] + text[s2:e2] + text[e1:s2] + text[s1:e1] + text[e2:]
    elif kind == "duplicate":
        text = text[:e1] + " " + text[s1:e1] + text[e1:]
    elif kind == "truncate":
        text = text[:s1]
    else:
        junk = draw(st.binary(min_size=1, max_size=12)).decode("latin-1")
        text = text[:s1] + junk + text[s1:]
    return path, text


@settings(max_examples=300, deadline=2000)
@given(case=mutation())
def test_mutated_programs_only_give_diagnostics(case):
    path, text = case
    workspace = Workspace(FIXTURE / "agents.xabsl")
    workspace.set_buffer(path, text)
    analysis = Queries(workspace.analyze())
    for d in analysis.diagnostics:
        assert d.code and d.message
        if d.span is not None:
            assert 0 <= d.span.start <= d.span.end
    # the queries the editor makes must not fail either
    for offset in (0, len(text) // 2, len(text)):
        analysis.completions_at(path, offset)
        analysis.hover_at(path, offset)
        analysis.references_at(path, offset)

