"""The DOT builders of xabsl.compiler.graphs: ids, styles, stability, escaping, rendering."""
from __future__ import annotations

import re

import pytest

from doc_factory import demo_model
from xabsl.compiler import graphs as G

NODE = re.compile(r'^\s*"([^"]+)" \[id="([^"]+)"', re.M)
EDGE = re.compile(r'^\s*"([^"]+)" -> "([^"]+)" \[(.*)\];$', re.M)


def nodes(dot: str) -> list[str]:
    return [m.group(2) for m in NODE.finditer(dot)]


def edges(dot: str) -> list[tuple[str, str, str]]:
    return [m.groups() for m in EDGE.finditer(dot)]


def node_attrs(dot: str, node_id: str) -> str:
    line = next(l for l in dot.splitlines() if l.strip().startswith(f'"{node_id}" ['))
    return line


def test_option_graph_node_ids_are_stable_names():
    dot = G.option_graph_dot(demo_model(), "demo")
    assert nodes(dot) == ["state_idle", "state_run", "state_done", "common_decision", "behavior_walk", "option_sub"]
    # the node name and the id attribute agree
    for name, node_id in (m.groups() for m in NODE.finditer(dot)):
        assert name == node_id


def test_states_are_in_a_cluster_and_callees_outside():
    dot = G.option_graph_dot(demo_model(), "demo")
    cluster = dot[dot.index("subgraph cluster_states"):]
    cluster = cluster[:cluster.index("\n  }")]
    assert '"state_idle"' in cluster and '"state_done"' in cluster
    assert "option_sub" not in cluster and "behavior_walk" not in cluster


def test_initial_and_target_states_are_drawn_distinctly():
    dot = G.option_graph_dot(demo_model(), "demo")
    assert 'shape="Mcircle"' in node_attrs(dot, "state_idle")
    assert 'shape="doublecircle"' in node_attrs(dot, "state_done")
    assert 'shape="circle"' in node_attrs(dot, "state_run")


def test_common_decision_is_one_node_with_one_edge_per_target():
    dot = G.option_graph_dot(demo_model(), "demo")
    assert 'label="any state"' in node_attrs(dot, "common_decision")
    cluster = dot[dot.index("subgraph cluster_states"):dot.index("\n  }")]
    assert '"common_decision"' in cluster
    dashed = [(s, d) for s, d, attrs in edges(dot) if 'style="dashed"' in attrs]
    assert dashed == [("common_decision", "state_done")]


def test_expanded_common_decision_edges_are_dashed_and_leave_every_other_state():
    dot = G.option_graph_dot(demo_model(), "demo", expand_common=True)
    assert "common_decision" not in dot
    dashed = [(s, d) for s, d, attrs in edges(dot) if 'style="dashed"' in attrs]
    assert dashed == [("state_idle", "state_done"), ("state_run", "state_done")]
    solid = [(s, d) for s, d, attrs in edges(dot) if 'style="dashed"' not in attrs and d.startswith("state_")]
    assert solid == [("state_idle", "state_run"), ("state_run", "state_idle")]


def test_transitions_carry_condition_descriptions_and_can_be_switched_off():
    model = demo_model()
    dot = G.option_graph_dot(model, "demo")
    assert 'label="ball seen"' in dot
    assert "label=" not in "".join(a for _s, _d, a in edges(G.option_graph_dot(model, "demo", edge_labels=False)))


def test_calls_are_linked_nodes_with_configurable_urls():
    model = demo_model()
    plain = G.option_graph_dot(model, "demo")
    assert "URL=" not in plain
    links = G.Links(option="opt/{name}.html", behavior=lambda n: f"bb.html#{n}", state="#s-{option}-{name}")
    dot = G.option_graph_dot(model, "demo", links=links)
    assert 'URL="opt/sub.html"' in node_attrs(dot, "option_sub")
    assert 'URL="bb.html#walk"' in node_attrs(dot, "behavior_walk")
    assert 'URL="#s-demo-run"' in node_attrs(dot, "state_run")
    assert ("state_run", "option_sub") in [(s, d) for s, d, _a in edges(dot)]
    assert ("state_idle", "behavior_walk") in [(s, d) for s, d, _a in edges(dot)]


def test_small_edit_keeps_other_node_ids_and_order():
    before = nodes(G.option_graph_dot(demo_model(), "demo"))
    after = nodes(G.option_graph_dot(demo_model(extra_state=True), "demo"))
    assert "state_extra" in after
    assert [n for n in after if n != "state_extra"] == before
    # and the output is a pure function of the model
    assert G.option_graph_dot(demo_model(), "demo") == G.option_graph_dot(demo_model(), "demo")


def test_escaping_of_quotes_backslashes_and_html_labels():
    model = demo_model()
    dot = G.option_graph_dot(model, "demo")
    assert r'a <quoted> \"case\"' in dot                       # quoted string label
    tree = G.decision_tree_dot(model, "demo", "run")
    assert "<B>a &lt;quoted&gt; &quot;case&quot;</B>" in tree    # HTML-like label
    assert "odd&quot;name\\x" in tree
    assert G.dot_quote('a"b\\c\nd') == '"a\\"b\\\\c\\nd"'
    assert G.html_escape("a<b & c>\"d\"\ne") == "a&lt;b &amp; c&gt;&quot;d&quot;<BR/>e"
    svg = G.render_svg(tree)                                    # Graphviz accepts it
    assert "a &lt;quoted&gt; &quot;case&quot;" in svg


def test_decision_tree_ids_follow_branch_paths_and_common_part_is_dashed():
    dot = G.decision_tree_dot(demo_model(), "demo", "run")
    assert nodes(dot) == ["dt_run_c", "dt_run_ct", "dt_run_s", "dt_run_st", "dt_run_se",
                          "dt_run_set", "dt_run_see"]
    assert "dashed" in node_attrs(dot, "dt_run_c") and "dashed" not in node_attrs(dot, "dt_run_s")
    assert ("dt_run_c", "dt_run_s") in [(s, d) for s, d, _a in edges(dot)]   # common "no" -> state tree
    own_only = G.decision_tree_dot(demo_model(), "demo", "run", include_common=False, id_prefix="x_")
    assert nodes(own_only)[0] == "x_s"


def test_agent_tree_and_call_graph():
    model = demo_model()
    tree = G.agent_tree_dot(model, "player")
    assert nodes(tree) == ["agent_player", "option_demo", "option_sub", "behavior_walk"]
    graph = G.call_graph_dot(model, focus_option="sub")
    assert 'fillcolor="#f5c542"' in node_attrs(graph, "option_sub")   # focus
    assert 'fillcolor="#9fd3a8"' in node_attrs(graph, "option_demo")  # caller
    assert "behavior_walk" not in nodes(graph)
    assert "behavior_walk" in nodes(G.call_graph_dot(model, "player", behaviors=True))
    with pytest.raises(KeyError):
        G.call_graph_dot(model, "nobody")
    with pytest.raises(KeyError):
        G.option_graph_dot(model, "missing")


def test_expression_text_parenthesises_by_precedence():
    from xabsl.compiler import model as M
    from doc_factory import boolean_input, ref, span
    a, b, c = (ref(boolean_input(n)) for n in "abc")
    one = M.DecimalLiteral("1", 1.0, span())
    two = M.DecimalLiteral("2", 2.0, span())
    assert G.expression_text(M.Logical("&&", M.Logical("||", a, b, span()), c, span())) == "(a || b) && c"
    assert G.expression_text(M.Logical("||", a, M.Logical("&&", b, c, span()), span())) == "a || b && c"
    assert G.expression_text(M.Arithmetic("-", one, M.Arithmetic("-", two, one, span()), span())) == "1 - (2 - 1)"
    assert G.expression_text(M.Not(M.Logical("&&", a, b, span()), span())) == "!(a && b)"
    cond = M.Conditional(a, one, M.Conditional(b, one, two, span()), span())
    assert G.expression_text(cond) == "a ? 1 : (b ? 1 : 2)"


def test_tiny_soccer_graphs_render(tiny_soccer):
    model = tiny_soccer.model
    for option in model.options.values():
        svg = G.render_svg(G.option_graph_dot(model, option.name), inline=True)
        assert svg.startswith("<svg")
        ids = re.findall(r'<g id="(state_[^"]+)" class="node">', svg)
        assert sorted(ids) == sorted(f"state_{s.name}" for s in option.states)   # one node per state
    play = model.options["play_soccer"]
    dot = G.option_graph_dot(model, "play_soccer")
    dashed_targets = {d for _s, d, a in edges(dot) if 'style="dashed"' in a}
    assert dashed_targets == {"state_finished", "state_wait"}
    assert len(G.render_svgs([G.agent_tree_dot(model, a.name) for a in model.agents])) == len(model.agents)
    assert play.initial_state.name == "wait"


def test_common_decision_node_renders_with_one_edge_per_target(tiny_soccer):
    model = tiny_soccer.model
    collapsed = G.option_graph_dot(model, "play_soccer")
    expanded = G.option_graph_dot(model, "play_soccer", expand_common=True)
    common = [(s, d) for s, d, a in edges(collapsed) if "common" in a]
    assert common == [("common_decision", "state_finished"), ("common_decision", "state_wait")]
    states = len(model.options["play_soccer"].states)
    assert len([1 for _s, _d, a in edges(expanded) if "common" in a]) == 2 * (states - 1)
    svg = G.render_svg(collapsed, inline=True)
    assert '<g id="common_decision" class="node">' in svg and ">any state</text>" in svg
    assert len(re.findall(r'<g id="common_transition__[^"]+" class="edge transition common">', svg)) == 2


def test_batch_rendering_equals_single_rendering(tiny_soccer):
    model = tiny_soccer.model
    dots = [G.decision_tree_dot(model, o.name, s.name) for o in model.options.values() for s in o.states]
    assert G.render_svgs(dots, batch=3, jobs=2) == [G.render_svg(d) for d in dots]


def test_missing_graphviz_is_a_clear_error(monkeypatch):
    monkeypatch.setenv("PATH", "/nonexistent")
    with pytest.raises(G.GraphvizMissing, match="apt-get install graphviz"):
        G.render_svg("digraph { a }")


def test_graphviz_syntax_error_is_reported():
    with pytest.raises(G.GraphvizError):
        G.render_svg("digraph { a -> }")


def test_call_graph_depth_limit_around_the_focus(tiny_soccer):
    model = tiny_soccer.model
    near = nodes(G.call_graph_dot(model, focus_option="play_striker", depth=1))
    assert sorted(n for n in near if n.startswith("option_")) == \
        ["option_go_to_ball", "option_kick_ball", "option_play_soccer", "option_play_striker"]
    only = nodes(G.call_graph_dot(model, focus_option="kick_ball", depth=0))
    assert [n for n in only if n.startswith("option_")] == ["option_kick_ball"]
    assert not any(n.startswith("agent_") for n in only)
