"""The Python API of the engine: registration, loading, ticks, the activation tree."""
import pytest

from xabsl.runtime import Engine, Param, SymbolType, format_number


def _worked_example(ic_text):
    e = Engine()
    e.enumeration("example.mode", {"example.mode.idle": 10, "example.mode.approach": 20, "example.mode.done": 30})
    mode = e.enumerated_output("example.mode", "example.mode")
    speed = e.decimal_output("example.speed")
    seen = e.boolean_input("example.ball_seen")
    calls = []
    state = {"d": 3000.0}

    def distance_to(x, y):
        calls.append((x, y))
        return state["d"]

    e.input_function("example.distance_to", SymbolType.DECIMAL, distance_to,
                     [Param.decimal("example.distance_to.x"), Param.decimal("example.distance_to.y")])
    stands = []
    e.basic_behavior("example_stand", lambda: stands.append(1))
    result = e.load(ic_text)
    assert result.ok, result.text()
    return e, mode, speed, seen, calls, state, stands


def test_worked_example_through_python(worked_example_ic):
    e, mode, speed, seen, calls, state, stands = _worked_example(worked_example_ic)
    seen.value = True
    e.execute(0)
    (root,) = e.activation_tree()
    assert (root.name, root.state, root.state_time) == ("ex_root", "idle", 0)
    assert [c.name for c in root.children] == ["example_stand"]
    assert speed.value == 0 and mode.value == "example.mode.idle"
    e.execute(1200)
    (root,) = e.activation_tree()
    assert root.state == "approaching" and root.transitioned and root.previous_state == "idle"
    child = root.children[0]
    assert (child.name, child.state, child.parameters) == ("ex_approach", "walk", {"ex_approach.speed": 200.0})
    assert len(calls) == 2 and calls[0] == (0.0, 0.0)
    assert speed.value == 200
    state["d"] = 400
    e.execute(1300)
    e.execute(1400)
    assert e.activation_tree()[0].state == "finished"
    assert e.output("example.was_close") is True
    assert e.outputs()["example.mode"] == "example.mode.done"
    seen.value = False
    e.execute(1500)
    assert e.activation_tree()[0].state == "idle"
    assert not e.errors_occurred


def test_load_errors_are_values():
    e = Engine()
    r = e.load("0 0 1 root 0 1 s n s 0 0 t nowhere 1 ag root")
    assert not r and not e.loaded
    (d,) = r.diagnostics
    assert d.code == "unknown-state" and d.line == 1 and "option 'root'" in d.context
    assert "error[unknown-state]" in r.text()


def test_basic_behavior_parameters_and_root_parameters():
    e = Engine()
    e.enumeration("foot", ["foot.left", "foot.right"])
    seen = []
    e.basic_behavior("kick", lambda f, strong, power: seen.append((f, strong, power)),
                     [Param.enumerated("kick.foot", "foot"), Param.boolean("kick.strong"), Param.decimal("kick.power")])
    r = e.load("0 0 1 root 1 d root.p 1 s n s 0 1 a kick 2 e foot kick.foot v foot.right b kick.strong v true "
               "t s 1 ag root")
    assert r.ok, r.text()
    assert e.set_root_parameter("root.p", 3)
    e.execute(0)
    assert seen == [(1, True, 0.0)]
    (root,) = e.activation_tree()
    assert root.parameters == {"root.p": 3.0}
    assert root.children[0].parameters == {"kick.foot": "foot.right", "kick.strong": True, "kick.power": 0.0}


def test_callback_exception_is_reraised_after_the_tick():
    e = Engine()
    out = e.decimal_output("out")

    raised = []

    def boom():
        if not raised:
            raised.append(1)
            raise RuntimeError("boom")

    e.basic_behavior("bb", boom)
    assert e.load("0 0 1 root 0 1 s n s 0 2 a bb 0 d out v 7 t s 1 ag root").ok
    with pytest.raises(RuntimeError, match="boom"):
        e.execute(0)
    assert out.value == 7  # the tick completed
    e.execute(1)  # the engine stays usable
    assert out.value == 7


def test_runtime_errors_are_reported():
    e = Engine()
    assert e.load("0 0 2 c 0 root 0 1 s n s 0 0 t s 1 s n s 0 2 o c 0 o c 0 t s 1 ag root").ok
    e.execute(0)
    assert e.errors_occurred and e.runtime_error_count == 1
    assert [d.code for d in e.diagnostics()] == ["option-executed-twice"]
    e.reset()
    assert not e.errors_occurred


def test_inputs_are_engine_storage():
    e = Engine()
    x = e.decimal_input("x")
    out = e.decimal_output("y")
    assert e.load("0 0 1 root 0 1 s n s 0 1 d y * i x 0 v 2 t s 1 ag root").ok
    for i in range(5):
        x.value = i
        e.execute(i)
        assert out.value == 2 * i
    with pytest.raises(AttributeError):
        out.value = 1


def test_agents_and_format_number():
    e = Engine()
    assert e.load("0 0 2 a 0 b 0 1 s n s 0 0 t s 1 s n s 0 0 t s 2 one a two b").ok
    assert e.agents() == ["one", "two"] and e.selected_agent == "one"
    assert e.select_agent("two") and not e.select_agent("three")
    e.execute(0)
    assert e.activation_tree()[0].name == "b"
    assert [format_number(v) for v in (4000.0, 0.5, -1e-07, 1e21)] == ["4000", "0.5", "-1e-07", "1e+21"]


def test_team_messages_arbitrate_a_capacity_state():
    from xabsl.runtime import TeamMessage

    ic = ("0 0 1 root 0 3 wait n cap c 1 sync s 2 wait "
          "0 0 i g s v 100 t cap t wait 0 0 i x t wait i g s v 300 t sync t cap 0 0 t sync 1 ag root")
    a, b = Engine(), Engine()
    for e, prio in ((a, 1), (b, 2)):
        assert e.load(ic).ok
        e.set_agent_priority(prio)
        e.set_synchronization_ticks(2)
    ma = mb = TeamMessage()
    states = []
    for t in range(0, 600, 100):
        for e, other in ((a, mb), (b, ma)):
            e.prepare_incoming_messages()
            e.process_incoming_message(other)
            e.execute(t)
        ma, mb = a.generate_outgoing_message(), b.generate_outgoing_message()
        states.append((a.activation_tree()[0].state, b.activation_tree()[0].state))
    assert states[3] == ("wait", "cap")  # t = 300: the higher priority enters
    assert states[-1] == ("wait", "cap")
    assert mb.executed == (0,) and mb.priority == 2


def test_wrong_return_type_is_a_type_error_and_the_engine_stays_consistent():
    e = Engine()
    e.input_function("f", SymbolType.DECIMAL, lambda: None)
    out = e.decimal_output("o")
    assert e.load("0 0 1 root 0 1 s n s 0 1 d o + i f 0 v 2 t s 1 ag root").ok
    for t in range(3):
        with pytest.raises(TypeError, match="expected a number"):
            e.execute(t)
        assert out.value == 2.0  # the tick completed with 0 for the bad value
    assert not e.errors_occurred and e.runtime_error_count == 0  # no option ran twice


def test_callbacks_referring_to_the_engine_are_collected():
    import gc
    import weakref

    class Sentinel:
        pass

    e = Engine()
    out = e.decimal_output("o")
    sentinel = Sentinel()
    e.input_function("f", SymbolType.DECIMAL, lambda: out.value + 1 + 0 * id(sentinel))  # a cycle via the engine
    assert e.load("0 0 1 root 0 1 s n s 0 1 d o i f 0 t s 1 ag root").ok
    e.execute(0)
    e.execute(1)
    assert out.value == 2
    ref = weakref.ref(sentinel)
    del e, out, sentinel
    gc.collect()
    assert ref() is None


ROOTS_IC = ("0 0 2 one 0 two 3 d two.p b two.q e foot two.f "
            "1 s n s 0 1 d x v 1 t s "
            "1 s n s 0 3 d x p two.p b b p two.q e f p two.f t s 1 first one")


def _roots_engine():
    from xabsl.runtime import RootActionError  # noqa: F401 (exported)
    e = Engine()
    e.enumeration("foot", ["foot.left", "foot.right"])
    outs = (e.decimal_output("x"), e.boolean_output("b"), e.enumerated_output("f", "foot"))
    assert e.load(ROOTS_IC).ok
    return e, outs


def test_a_chosen_option_runs_as_the_root_with_typed_parameters_until_reset():
    e, (x, b, f) = _roots_engine()
    assert [(p.name, p.type, p.enumeration) for p in e.option_parameters("two")] == [
        ("two.p", SymbolType.DECIMAL, ""), ("two.q", SymbolType.BOOLEAN, ""), ("two.f", SymbolType.ENUMERATED, "foot")]
    assert e.enumeration_elements("foot") == ["foot.left", "foot.right"]
    e.execute(0)
    assert [n.name for n in e.activation_tree()] == ["one"] and x.value == 1
    e.run_option("two", {"p": 5, "two.q": True, "f": "foot.right"})   # short or full names
    assert e.root_action_count == 1
    e.execute(10)
    (root,) = e.activation_tree()
    assert root.name == "two" and root.parameters == {"two.p": 5.0, "two.q": True, "two.f": "foot.right"}
    assert (x.value, b.value, f.value) == (5.0, True, "foot.right")
    e.run_option("two")   # unset parameters are 0 / false / the first element
    e.execute(20)
    assert (x.value, b.value, f.value) == (0.0, False, "foot.left")
    assert e.add_root_option("one") == 1 and e.root_action_count == 2
    e.execute(30)
    assert [n.name for n in e.activation_tree()] == ["two", "one"]
    e.reset_root_actions()
    e.execute(40)
    assert [n.name for n in e.activation_tree()] == ["one"]


@pytest.mark.parametrize("option, parameters, message", [
    ("three", {}, "no option 'three' (options: one, two)"),
    ("two", {"z": 1}, "option 'two' has no parameter 'z' (parameters: two.p, two.q, two.f)"),
    ("two", {"p": True}, "parameter 'two.p' is decimal: a finite number, not True"),
    ("two", {"p": "7"}, "parameter 'two.p' is decimal"),
    ("two", {"p": float("inf")}, "parameter 'two.p' is decimal"),
    ("two", {"q": 1}, "parameter 'two.q' is boolean: true or false, not 1"),
    ("two", {"f": "foot.middle"}, "parameter 'two.f' is enumerated: one of foot.left, foot.right, not 'foot.middle'"),
    ("two", {"f": 1}, "parameter 'two.f' is enumerated"),
])
def test_a_wrong_root_option_is_refused_with_a_clear_error_and_changes_nothing(option, parameters, message):
    from xabsl.runtime import RootActionError
    e, _ = _roots_engine()
    e.run_option("two", {"p": 2})
    with pytest.raises(RootActionError) as info:
        e.run_option(option, parameters)
    assert message in str(info.value)
    with pytest.raises(RootActionError):
        e.add_root_option(option, parameters)
    e.execute(0)
    (root,) = e.activation_tree()
    assert root.name == "two" and root.parameters["two.p"] == 2.0 and e.root_action_count == 1


def test_a_root_option_is_part_of_the_saved_state():
    e, (x, _, _) = _roots_engine()
    e.run_option("two", {"p": 9})
    blob = e.save_state()
    other, (x2, _, _) = _roots_engine()
    assert other.restore_state(blob)
    other.execute(5)
    assert other.activation_tree()[0].name == "two" and x2.value == 9


def test_profiling_gives_each_node_its_inclusive_time_and_never_enters_the_state():
    kicks = []
    e2 = Engine()
    e2.enumeration("foot", ["foot.left", "foot.right"])
    e2.basic_behavior("kick", lambda f, strong, power: kicks.append(sum(range(2000))),
                      [Param.enumerated("kick.foot", "foot"), Param.boolean("kick.strong"), Param.decimal("kick.power")])
    assert e2.load("0 0 2 inner 0 root 0 1 s n s 0 1 a kick 0 t s 1 s n s 0 2 o inner 0 a kick 0 t s "
                   "1 ag root").ok
    e2.execute(0)
    assert not e2.profiling and all(n.time_ns == 0 for n in _flat(e2.activation_tree()))
    plain = e2.save_state()
    e2.set_profiling(True)
    assert e2.profiling
    e2.execute(33)
    (root,) = e2.activation_tree()
    assert [c.name for c in root.children] == ["inner", "kick"] and root.children[0].children[0].name == "kick"
    for node in _flat([root]):
        assert node.time_ns > 0
        assert node.time_ns >= sum(c.time_ns for c in node.children)
    # the time is for display: a state saved with profiling on restores with none
    saved = e2.save_state()
    assert len(saved) == len(plain)
    assert e2.restore_state(saved) and all(n.time_ns == 0 for n in _flat(e2.activation_tree()))
    e2.set_profiling(False)
    e2.execute(66)
    assert all(n.time_ns == 0 for n in _flat(e2.activation_tree()))


def _flat(nodes):
    for n in nodes:
        yield n
        yield from _flat(n.children)
