"""The decision mapping (`xabsl.compiler.decision_paths`): one walk of a state's decision in the
engine's order, checked against the intermediate code read back, the real engine's reported
leaves and the decision-tree graph's node ids, on the bundled soccer example, the tiny_soccer
fixture and the golden behaviors.

Where a stored intermediate code exists (the reference compiler's for tiny_soccer, the golden
files), the trees and the engine run come from it, so the check does not go through the back end
that uses the mapping itself."""
from __future__ import annotations

import re
from collections import Counter
from pathlib import Path

import pytest

from tests.compile.ic_reader import read_ic
from tests.compile.golden_cases import GOLDEN
from tests.fixture_paths import TINY_SOCCER, TINY_SOCCER_EXPECTED
from xabsl.compiler import compile_project
from xabsl.compiler import graphs as G
from xabsl.compiler.backends.ic import emit_ic
from xabsl.compiler.backends.symtab import emit_symtab
from xabsl.compiler.decision_paths import DecisionNodeKind, leaf_id, state_decision

ROOT = Path(__file__).resolve().parents[2]
SOCCER = ROOT / "examples" / "behaviors" / "soccer" / "agents.xabsl"
# name -> (agents file, stored intermediate code and symbol table, or None: compile them)
BEHAVIORS = {
    "soccer_example": (SOCCER, None),
    "tiny_soccer": (TINY_SOCCER / "agents.xabsl", (TINY_SOCCER_EXPECTED / "tiny_soccer.ic",
                                                    TINY_SOCCER_EXPECTED / "tiny_soccer.syms")),
    **{case: (GOLDEN / case / "agents.xabsl", (GOLDEN / case / "expected.ic", GOLDEN / case / "expected.syms"))
       for case in ("worked_example", "constructs", "spec_fragments")},
}
# distinct leaves, and of them in a common tree, the engine must report at least, on random inputs
REACHED = {"soccer_example": (50, 10), "tiny_soccer": (25, 5), "worked_example": (3, 1), "constructs": (5, 0),
           "spec_fragments": (3, 0)}


@pytest.fixture(scope="module", params=sorted(BEHAVIORS))
def compiled(request):
    agents, stored = BEHAVIORS[request.param]
    result = compile_project(agents)
    assert not result.has_errors, [d.message for d in result.errors]
    model = result.model
    if stored is None:
        return request.param, model, emit_ic(model), emit_symtab(model)
    ic, syms = (p.read_bytes().decode("utf-8") for p in stored)
    return request.param, model, ic, syms


def _decisions(model):
    for option in model.options.values():
        for state in option.states:
            yield option, state, state_decision(option, state)


def test_every_state_matches_the_tree_of_the_intermediate_code(compiled):
    _, model, ic, _ = compiled
    program = read_ic(ic)
    states = 0
    for option, state, decision in _decisions(model):
        tree = program.options[option.name].decisions[[s for s, _ in program.options[option.name].states].index(state.name)]
        mine = ["i" if n.kind is DecisionNodeKind.CONDITION else n.target.name for n in decision.nodes]
        assert mine == tree, (option.name, state.name)
        assert [n.leaf_index for n in decision.leaves] == list(range(len(decision.leaves)))
        states += 1
    assert states == sum(len(o.states) for o in model.options.values()) > 0


def test_the_engine_reports_the_leaf_the_mapping_names(compiled):
    """Runs the real engine on the compiled behavior with the trace driver's random inputs, every
    agent, several seeds and hold times: every (state, leaf index) the engine reports is a leaf of
    the mapping that selects the state the engine says the tree chose."""
    from xabsl.runtime import Engine

    name, model, ic, syms = compiled
    decisions = {(o.name, s.name): d for o, s, d in _decisions(model)}
    seen: Counter = Counter()
    for agent in model.agents:
        for seed, hold in ((1, 1), (2, 7), (3, 40), (4, 150)):
            engine = Engine()
            engine.use_random_host(syms, seed, hold)
            loaded = engine.load(ic)
            assert loaded.ok, loaded.text()
            assert engine.select_agent(agent.name)
            for tick in range(1500):
                engine.begin_tick(tick)
                engine.execute(33 * tick)
                stack = list(engine.activation_tree())
                while stack:
                    node = stack.pop()
                    stack.extend(node.children)
                    if node.kind != "option":
                        continue
                    decision = decisions[(node.name, node.previous_state)]
                    leaf = decision.leaf(node.decision_leaf)
                    assert leaf is not None and leaf.is_leaf, (node.name, node.previous_state, node.decision_leaf)
                    assert leaf.target.name == node.decision_target, (node.name, node.previous_state, leaf.id)
                    assert leaf_id(model, node.name, node.previous_state, node.decision_leaf) == leaf.id
                    seen[(node.name, node.previous_state, leaf.id)] += 1
    leaves = sum(len(d.leaves) for d in decisions.values())
    # the random inputs reach many leaves, common and own ones (the tiny fixture nearly all of them;
    # of the example's 286, with the common trees counted once per state, about 80)
    common = sum(1 for o, s, i in seen if decisions[(o, s)].node(i).common)
    want, want_common = REACHED[name]
    assert len(seen) >= want and common >= want_common and len(seen) > common, \
        f"{name}: {len(seen)} of {leaves} leaves reached, {common} common"


_NODE = re.compile(r'^  "([^"]+)" \[id="([^"]+)"', re.M)
_EDGE = re.compile(r'^  "([^"]+)" -> "([^"]+)" \[id="[^"]*", label="(yes|no)"', re.M)


def test_decision_graph_node_ids_are_the_mapping_ids(compiled):
    _, model, _, _ = compiled
    for option, state, decision in _decisions(model):
        dot = G.decision_tree_dot(model, option.name, state.name)
        ids = [G.decision_node_id(state.name, n.id) for n in decision.nodes]
        assert [m.group(2) for m in _NODE.finditer(dot)] == ids
        edges = {(G.decision_node_id(state.name, n.parent), G.decision_node_id(state.name, n.id),
                  "yes" if n.branch else "no") for n in decision.nodes if n.parent is not None}
        assert {m.groups() for m in _EDGE.finditer(dot)} == edges


def test_ids_paths_spans_and_lookups_on_the_fixture():
    model = compile_project(TINY_SOCCER / "agents.xabsl").model
    option = model.options["play_soccer"]
    wait = state_decision(option, option.state("wait"))
    # the common chain (c, its else ce) and then the state's own tree as its final else (s ...)
    assert [(n.id, n.kind.value, n.common) for n in wait.nodes] == [
        ("c", "condition", True), ("ct", "leaf", True), ("ce", "condition", True), ("cet", "leaf", True),
        ("s", "condition", False), ("st", "leaf", False), ("se", "leaf", False)]
    assert [(n.id, n.target.name) for n in wait.leaves] == [("ct", "finished"), ("cet", "wait"), ("st", "attack"),
                                                            ("se", "support")]
    assert wait.node("s").parent == "ce" and wait.node("s").branch is False
    assert [(step.id, value) for step, value in wait.path_to(wait.leaf(3))] == [("c", False), ("ce", False), ("s", False)]
    assert wait.leaf(4) is None and wait.leaf(-1) is None and wait.node("x") is None

    text = Path(option.file).read_text()
    goto_attack = text.index("goto attack", text.index("initial state wait"))
    assert wait.node_at(goto_attack + 2).id == "st"                      # the innermost node: the leaf
    assert wait.node_at(wait.node("s").span.start).id == "s"             # the `if`, not its branches
    assert text[wait.leaf(2).span.start:wait.leaf(2).span.end].startswith("goto attack")

    # a state without decision block stays: an implicit leaf at the state's name, after the common tree
    finished = state_decision(option, option.state("finished"))
    stay = finished.node("s")
    assert stay.implicit and stay.is_leaf and stay.target is option.state("finished") and stay.leaf_index == 2
    assert text[stay.span.start:stay.span.end] == "finished"
    assert leaf_id(model, "play_soccer", "finished", 2) == "s"
    assert leaf_id(model, "play_soccer", "nowhere", 0) is None and leaf_id(model, "nothing", "wait", 0) is None


def test_ids_stay_when_the_source_changes_elsewhere():
    agents = TINY_SOCCER / "agents.xabsl"
    path = TINY_SOCCER / "Options" / "play_soccer.xabsl"
    before = compile_project(agents).model
    text = path.read_text()
    # a new branch in the else of attack's tree, and a new state before it
    edited = text.replace("""      else
        stay;
    }
    action {
      striker.active = true;""", """      else if (ball.seen)
        goto support;
      else
        stay;
    }
    action {
      striker.active = true;""").replace("  state attack {", "  state extra {\n    decision { else stay; }\n    action { stand_still(); }\n  }\n\n  state attack {")
    assert edited != text
    after = compile_project(agents, {path: edited}).model

    def ids(model, state):
        option = model.options["play_soccer"]
        return {n.id: (n.kind, n.target.name if n.target else None) for n in state_decision(option, option.state(state)).nodes}

    for state in ("wait", "support", "finished"):
        assert ids(after, state) == ids(before, state)
    old, new = ids(before, "attack"), ids(after, "attack")
    assert {k: v for k, v in new.items() if k in old and k != "se"} == {k: v for k, v in old.items() if k != "se"}
    assert new["se"][0] is DecisionNodeKind.CONDITION and new["set"][1] == "support" and new["see"][1] == "attack"
