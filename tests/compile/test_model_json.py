"""The JSON model: valid against its schema, and what it says about tiny_soccer."""
from __future__ import annotations

import json

import pytest

from golden_cases import REPO, case_paths, compile_ok
from schema_check import errors
from xabsl.compiler.backends.model_json import emit_model_json

SCHEMA = json.loads((REPO / "xabsl" / "compiler" / "backends" / "model.schema.json").read_text())


def _document(case: str) -> dict:
    return json.loads(emit_model_json(compile_ok(case_paths(case)[0]).model))


@pytest.mark.parametrize("case", ["tiny_soccer", "worked_example", "constructs", "untitled"])
def test_valid_against_the_schema(case):
    problems = errors(_document(case), SCHEMA)
    assert not problems, "\n".join(problems[:20])


def test_the_validator_rejects_broken_documents():
    doc = _document("worked_example")
    doc["options"][0]["states"][0]["actions"][0]["kind"] = "jump"
    del doc["agents"][0]["root"]
    doc["extra"] = 1
    problems = errors(doc, SCHEMA)
    assert any("unexpected 'extra'" in p for p in problems)
    assert any("missing 'root'" in p for p in problems)
    assert any("actions[0]" in p for p in problems)


def test_tiny_soccer_content():
    doc = _document("tiny_soccer")
    assert doc["schema"] == "xabsl-model/1"
    assert doc["title"] == "Tiny Soccer"
    assert doc["agents_file"] == "agents.xabsl"
    assert [(a["name"], a["root"]) for a in doc["agents"]] == [("soccer", "play_soccer"),
                                                               ("striker_test", "play_striker")]
    assert doc["files"][1] == "Symbols/soccer_symbols.xabsl"
    options = {o["name"]: o for o in doc["options"]}
    soccer = options["play_soccer"]
    assert soccer["file"] == "Options/play_soccer.xabsl"
    assert soccer["span"]["file"] == "Options/play_soccer.xabsl" and soccer["span"]["line"] >= 1
    assert soccer["common_decision"]["kind"] == "if"
    wait = soccer["states"][0]
    assert wait["name"] == "wait" and wait["initial"]
    assert {(t["target"], t["common"]) for t in wait["transitions"]} == {
        ("finished", True), ("wait", True), ("attack", False), ("support", False)}
    finished = soccer["states"][3]
    assert finished["target"] and finished["decision"] is None
    assert {(t["target"], t["common"], t["stay"]) for t in finished["transitions"]} == {
        ("finished", True, False), ("wait", True, False), ("finished", False, True)}
    support = soccer["states"][2]
    call = support["actions"][2]
    assert call["kind"] == "option" and call["callee"] == "go_to_ball"
    assert [(a["parameter"], a["value"]["kind"]) for a in call["arguments"]] == [
        ("go_to_ball.distance", "number"), ("go_to_ball.fast", "boolean")]
    striker = options["play_striker"]
    assert [s["cooperation"] for s in striker["states"]] == [
        None, {"kind": "capacity", "number": 1}, {"kind": "synchronized", "number": 0}]
    assert {"kind": "option", "callee": "kick_ball"} in striker["calls"]
    kick = options["kick_ball"]
    assert kick["parameters"][0]["type"] == "enumerated" and kick["parameters"][0]["enumeration"] == "foot"
    inputs = {s["name"]: s for s in doc["input_symbols"]}
    assert inputs["ball.distance"]["bounds"] == [0, 12000] and inputs["ball.distance"]["measure"] == "mm"
    assert inputs["ball.x"]["bounds"] is None
    assert [p["qualified"] for p in inputs["ball.reachable_with"]["parameters"]] == [
        "ball.reachable_with.foot", "ball.reachable_with.tolerance"]
    outputs = {s["name"]: s for s in doc["output_symbols"]}
    assert outputs["head.mode"]["kind"] == "internal" and outputs["motion.speed"]["kind"] == "output"
    constants = {c["name"]: c for c in doc["constants"]}
    assert constants["own_goal.x"]["text"] == "-4500" and constants["own_goal.x"]["value"] == -4500
    enums = {e["name"]: e for e in doc["enumerations"]}
    assert enums["head.mode"]["internal"] and [e["qualified"] for e in enums["foot"]["elements"]] == [
        "foot.left", "foot.right"]
    behaviors = {b["name"]: b for b in doc["basic_behaviors"]}
    assert [p["name"] for p in behaviors["walk"]["parameters"]] == ["x", "y", "rot"]
    assert behaviors["walk"]["description"] == "Walks with the given speeds."


def test_common_action_and_paths_are_relative():
    doc = _document("constructs")
    root = next(o for o in doc["options"] if o["name"] == "cover_root")
    assert [a["kind"] for a in root["common_action"]] == ["assign", "behavior"]
    text = json.dumps(doc)
    assert str(REPO) not in text and "\\\\" not in text


def test_worked_example_golden():
    """Pins the format: any change to the JSON model shows up as a reviewed diff."""
    from golden_cases import GOLDEN, check_golden

    text = emit_model_json(compile_ok(case_paths("worked_example")[0]).model, indent=2)
    check_golden(GOLDEN / "worked_example" / "expected.json", text.encode("utf-8"), writable=True)
    assert json.loads(text) == json.loads(emit_model_json(compile_ok(case_paths("worked_example")[0]).model))


def test_a_range_bound_with_a_tab_after_its_sign_is_a_number():
    """`[-<tab>90..90]` is a valid range: the bound keeps no blank of any kind, in the JSON model
    and in the symbol table (the engine reads the bound as a decimal)."""
    from golden_cases import FIXTURE
    from xabsl.compiler import compile_project
    from xabsl.compiler.backends.symtab import emit_symtab

    behaviors = FIXTURE / "BasicBehaviors" / "soccer_behaviors.xabsl"
    text = behaviors.read_text()
    assert "float rot [-90..90]" in text
    result = compile_project(FIXTURE / "agents.xabsl", {behaviors: text.replace("[-90..90]", "[- \t90..90]")})
    assert not result.has_errors
    doc = json.loads(emit_model_json(result.model))
    rot = [p for b in doc["basic_behaviors"] for p in b["parameters"] if p["name"] == "rot"]
    assert rot and rot[0]["bounds"] == [-90.0, 90.0]
    assert emit_symtab(result.model) == emit_symtab(compile_ok(FIXTURE / "agents.xabsl").model)

