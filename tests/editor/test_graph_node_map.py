"""The node map the IDE server sends with each graph: every node id of the option graph, the
decision tree and the call graph is in it, with what the node is and where its source is."""
from __future__ import annotations

import json
import re
import shutil

import pytest
from starlette.testclient import TestClient

from editor.server.app import create_app
from editor.server.project import Project
from fixture_paths import TINY_SOCCER as FIXTURE

PATH = "Options/play_soccer.xabsl"
NODE_IDS = re.compile(r'^\s*"([^"]+)" \[id="', re.M)


@pytest.fixture
def behavior(tmp_path):
    root = tmp_path / "behavior"
    shutil.copytree(FIXTURE, root, ignore=shutil.ignore_patterns("expected"))
    return root


def graph_of(behavior, **focus) -> dict:
    app = create_app(Project.open(behavior), watch=False, allowed_hosts=["testserver"])
    text = (behavior / PATH).read_text()
    with TestClient(app) as client, client.websocket_connect("/ws") as ws:
        ws.send_text(json.dumps({"type": "open", "path": PATH, "text": text, "version": 1}))
        ws.send_text(json.dumps({"type": "focus", "path": PATH, **focus}))
        while True:
            message = ws.receive_json()
            if message["type"] == "graph" and message.get("version") == 1 and (
                    "state" not in focus or message.get("decision_state") == focus["state"]):
                return message


def source(behavior, span) -> str:
    text = (behavior / span["path"]).read_text()
    return text[span["from"]:span["to"]]   # the fixture is ASCII: UTF-16 offsets are offsets


def test_every_node_of_the_option_graph_and_the_decision_tree_is_in_the_map(behavior):
    graph = graph_of(behavior, view="decision", state="wait")
    nodes = graph["node_map"]
    for dot in (graph["dot"], graph["decision_dot"]):
        ids = NODE_IDS.findall(dot)
        assert ids and set(ids) <= nodes.keys()
    assert nodes["state_attack"]["kind"] == "state" and source(behavior, nodes["state_attack"]["span"]).startswith("state attack")
    assert nodes["common_decision"]["kind"] == "common_decision"
    assert nodes["option_go_to_ball"]["kind"] == "option" and nodes["behavior_stand_still"]["kind"] == "behavior"

    tree = {node_id: n for node_id, n in nodes.items() if n["kind"] in ("condition", "leaf")}
    assert list(tree) == NODE_IDS.findall(graph["decision_dot"])   # pre-order, as the engine counts leaves
    leaves = [n for n in tree.values() if n["kind"] == "leaf"]
    assert [n["decision"]["leaf_index"] for n in leaves] == list(range(len(leaves)))
    assert [(n["decision"]["id"], n["decision"]["target"], n["decision"]["common"]) for n in leaves] == [
        ("ct", "finished", True), ("cet", "wait", True), ("st", "attack", False), ("se", "support", False)]
    assert source(behavior, tree["dt_wait_ct"]["span"]) == "goto finished;"
    assert source(behavior, tree["dt_wait_se"]["span"]) == "goto support;"
    assert source(behavior, tree["dt_wait_c"]["span"]) == "game.phase == finished"
    assert source(behavior, tree["dt_wait_s"]["span"]) == "team.role == striker"
    for leaf in leaves:
        assert nodes[leaf["decision"]["target_node"]] == {"kind": "state", "name": leaf["decision"]["target"],
                                                          "span": nodes[leaf["decision"]["target_node"]]["span"]}


def test_a_state_without_decision_block_stays_at_its_name(behavior):
    nodes = graph_of(behavior, view="decision", state="finished")["node_map"]
    stay = nodes["dt_finished_s"]
    assert stay["kind"] == "leaf" and stay["decision"]["implicit"] and stay["decision"]["target"] == "finished"
    assert source(behavior, stay["span"]) == "finished"


def test_the_call_graph_nodes_are_in_the_map(behavior):
    graph = graph_of(behavior, view="agents")
    ids = NODE_IDS.findall(graph["call_dot"])
    assert ids and set(ids) <= graph["node_map"].keys()
    kinds = {graph["node_map"][i]["kind"] for i in ids}
    assert {"agent", "option"} <= kinds
    assert source(behavior, graph["node_map"]["option_play_striker"]["span"]) == "play_striker"


EDGES = re.compile(r'^\s*"state_([^"]+)" -> "state_([^"]+)" \[id="([^"]+)"', re.M)
COMMON_EDGES = re.compile(r'^\s*"common_decision" -> "state_([^"]+)" \[id="([^"]+)"', re.M)
GRAPH_ID = re.compile(r'^\s*graph \[id="([^"]+)"', re.M)


@pytest.mark.parametrize("expand", [False, True])
def test_every_transition_and_the_graphs_themselves_are_in_the_map(behavior, expand):
    graph = graph_of(behavior, view="decision", state="wait", expand_common=expand)
    nodes = graph["node_map"]
    edges = EDGES.findall(graph["dot"])
    assert edges and (COMMON_EDGES.findall(graph["dot"]) or expand)
    for source_state, target, edge_id in edges:
        assert (nodes[edge_id]["kind"], nodes[edge_id]["name"], nodes[edge_id]["target"]) == (
            "transition", source_state, target)
    for target, edge_id in COMMON_EDGES.findall(graph["dot"]):
        assert (nodes[edge_id]["kind"], nodes[edge_id]["name"], nodes[edge_id]["target"]) == ("transition", "", target)
    option_graph = GRAPH_ID.findall(graph["dot"])[0]        # the top graph's (a cluster has one too)
    decision_graph = GRAPH_ID.findall(graph["decision_dot"])[0]
    assert (nodes[option_graph]["kind"], nodes[option_graph]["name"]) == ("option_graph", "play_soccer")
    assert (nodes[decision_graph]["kind"], nodes[decision_graph]["name"]) == ("decision_graph", "wait")
