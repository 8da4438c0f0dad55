"""Array-bound symbols, native kernels, array basic behaviors, execute_all and run-time state through the binding."""
from __future__ import annotations

import math
import random
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from xabsl.cli import main
from xabsl.runtime import Engine, Param, SymbolType, execute_all
from xabsl.runtime.symbol_table import read_declarations

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "behaviors" / "soccer" / "agents.xabsl"

D, B, E = SymbolType.DECIMAL, SymbolType.BOOLEAN, SymbolType.ENUMERATED

# The example's input functions and the native kernels that compute them.
KERNELS = {
    "math.abs": "abs", "math.min": "min", "math.max": "max", "math.clip": "clip", "math.distance": "distance",
    "math.normalize": "normalize_deg", "field.angle_to": "field_angle_to", "field.direction_to": "field_direction_to",
    "field.distance_to": "field_distance_to", "field.to_robot_x": "field_to_robot_x",
    "field.to_robot_y": "field_to_robot_y",
}
POSE = ("robot_pose.x", "robot_pose.y", "robot_pose.angle")


# ------------------------------------------------------------------ Python references of the kernels

def _normalize(a: float) -> float:
    return 180 - (180 - a) % 360  # (-180, 180]


def _to_robot(x, y, rx, ry, rh):
    dx, dy, h = x - rx, y - ry, math.radians(rh)
    return dx * math.cos(h) + dy * math.sin(h), -dx * math.sin(h) + dy * math.cos(h)


REFERENCE = {
    "abs": lambda pose, v: abs(v),
    "min": lambda pose, a, b: min(a, b),
    "max": lambda pose, a, b: max(a, b),
    "clip": lambda pose, v, lo, hi: max(lo, min(hi, v)),
    "distance": lambda pose, x1, y1, x2, y2: math.hypot(x2 - x1, y2 - y1),
    "normalize_deg": lambda pose, a: _normalize(a),
    "field_angle_to": lambda p, x, y: _normalize(math.degrees(math.atan2(y - p[1], x - p[0])) - p[2]),
    "field_direction_to": lambda p, x, y: _normalize(math.degrees(math.atan2(y - p[1], x - p[0]))),
    "field_distance_to": lambda p, x, y: math.hypot(x - p[0], y - p[1]),
    "field_to_robot_x": lambda p, x, y: _to_robot(x, y, *p)[0],
    "field_to_robot_y": lambda p, x, y: _to_robot(x, y, *p)[1],
}
ARITY = {"abs": 1, "min": 2, "max": 2, "clip": 3, "distance": 4, "normalize_deg": 1, "field_angle_to": 2,
         "field_direction_to": 2, "field_distance_to": 2, "field_to_robot_x": 2, "field_to_robot_y": 2}


# ------------------------------------------------------------------ the soccer example

@pytest.fixture(scope="session")
def soccer(tmp_path_factory) -> tuple[str, str]:
    out = tmp_path_factory.mktemp("soccer")
    ic, syms = out / "behavior.ic", out / "behavior.syms"
    assert main(["compile", str(EXAMPLE), "-o", str(ic), "--symbol-table", str(syms)]) == 0
    return ic.read_text(encoding="latin-1"), syms.read_text()


class ArrayHost:
    """The soccer example bound to arrays only: no Python call per symbol or tick."""

    def __init__(self, ic: str, syms: str, agent: str = "soccer") -> None:
        self.engine = e = Engine()
        self.decls = read_declarations(syms)
        self.inputs: dict[str, int] = {}
        self.outputs: dict[str, int] = {}
        self.behaviors: dict[str, tuple[int, list[int]]] = {}
        self.elements: dict[str, list[str]] = {}
        for kind, name, rest, params in self.decls:
            if kind == "enum":
                e.enumeration(name, rest)
                self.elements[name] = rest
            elif kind in ("din", "bin", "ein") and not params:
                self.inputs[name] = e.array_input(name, {"din": D, "bin": B, "ein": E}[kind], rest[0] if kind == "ein" else "")
        pose = [self.inputs[p] for p in POSE]
        for kind, name, rest, params in self.decls:
            if kind == "din" and params:
                kernel = KERNELS[name]
                assert e.native_function(name, D, kernel, [Param.decimal(p) for p in params],
                                         pose if kernel.startswith("field_") else ())
            elif kind in ("dout", "bout", "eout"):
                self.outputs[name] = e.array_output(name, {"dout": D, "bout": B, "eout": E}[kind],
                                                    rest[0] if kind == "eout" else "")
            elif kind == "bb":
                self.behaviors[name] = e.array_basic_behavior(name, [Param.decimal(p) for p in params])
        result = e.load(ic)
        assert result.ok, result.text()
        assert e.select_agent(agent)


class CallbackHost:
    """The same behavior through the per-symbol API with Python functions and basic behaviors."""

    def __init__(self, ic: str, syms: str, agent: str = "soccer") -> None:
        self.engine = e = Engine()
        self.symbols: dict[str, object] = {}
        self.outputs: dict[str, object] = {}
        self.calls: dict[str, tuple] = {}
        self.values: dict[str, float] = {}
        self.function_calls = 0
        for kind, name, rest, params in read_declarations(syms):
            if kind == "enum":
                e.enumeration(name, rest)
            elif kind == "din" and params:
                e.input_function(name, D, lambda *a, ref=REFERENCE[KERNELS[name]]: self._call(ref, a),
                                 [Param.decimal(p) for p in params])
            elif kind in ("din", "bin"):
                self.symbols[name] = (e.decimal_input if kind == "din" else e.boolean_input)(name)
            elif kind == "ein":
                self.symbols[name] = e.enumerated_input(name, rest[0])
            elif kind in ("dout", "bout"):
                self.outputs[name] = (e.decimal_output if kind == "dout" else e.boolean_output)(name)
            elif kind == "eout":
                self.outputs[name] = e.enumerated_output(name, rest[0])
            elif kind == "bb":
                e.basic_behavior(name, lambda *a, name=name: self.calls.__setitem__(name, a),
                                 [Param.decimal(p) for p in params])
        result = e.load(ic)
        assert result.ok, result.text()
        assert e.select_agent(agent)

    def _call(self, ref, args):
        self.function_calls += 1
        return ref([self.values[p] for p in POSE], *args)


class Inputs:
    """Pseudo-random input rows for the example that change every few ticks (so timers matter)."""

    def __init__(self, host: ArrayHost, seed: int, hold: int = 7) -> None:
        self.host, self.rng, self.hold = host, random.Random(seed), hold
        self.kinds = {name: (kind, rest) for kind, name, rest, params in host.decls}
        self.row = np.zeros(len(host.inputs))

    # Mostly on the field and playing, so the game reaches the walking and kicking options.
    RARE = {"game.penalized": 0.03, "robot.fallen": 0.03}
    GAME_STATES = [0, 1, 1, 2, 3, 3, 3, 3, 3, 3, 3, 4]  # _initial, ready, set, playing, finished

    def next(self, t: int) -> np.ndarray:
        if t % self.hold == 0:
            for name, k in self.host.inputs.items():
                kind, rest = self.kinds[name]
                if kind == "bin":
                    self.row[k] = self.rng.random() < self.RARE.get(name, 0.5)
                elif name == "game.state":
                    self.row[k] = self.rng.choice(self.GAME_STATES)
                elif kind == "ein":
                    self.row[k] = self.rng.randrange(len(self.host.elements[rest[0]]))
                else:
                    lo, hi = (-1000.0, 1000.0) if rest[0] == "-" else (float(rest[0]), float(rest[1]))
                    self.row[k] = self.rng.uniform(lo, hi)
        return self.row.copy()


def _flat_states(e: Engine) -> list[tuple[int, int]]:
    """[option, state] of the option nodes of activation_tree(), pre-order, as indices."""
    names, out = e.option_names(), []

    def walk(n):
        if n.kind == "option":
            o = names.index(n.name)
            out.append((o, e.state_names(o).index(n.state)))
        for c in n.children:
            walk(c)

    for r in e.activation_tree():
        walk(r)
    return out


# ------------------------------------------------------------------ array inputs and outputs

TYPED_IC = ("0 0 1 root 0 1 s n s 0 5 d out.d i in.d 0 b out.b i in.b 0 e out.e i in.e 0 "
            "d out.back o out.d e out.e2 q i in.b 0 v col.g v col.b t s 1 ag root")


def _typed_engine() -> tuple[Engine, dict[str, int]]:
    e = Engine()
    e.enumeration("col", ["col.r", "col.g", "col.b"])
    idx = {"in.d": e.array_input("in.d", D), "in.b": e.array_input("in.b", B),
           "in.e": e.array_input("in.e", E, "col"),
           "out.d": e.array_output("out.d", D), "out.b": e.array_output("out.b", B),
           "out.e": e.array_output("out.e", E, "col"), "out.back": e.array_output("out.back", D),
           "out.e2": e.array_output("out.e2", E, "col")}
    r = e.load(TYPED_IC)
    assert r.ok, r.text()
    return e, idx


def test_array_inputs_and_outputs_are_typed_views():
    e, idx = _typed_engine()
    assert [idx[k] for k in ("in.d", "in.b", "in.e")] == [0, 1, 2]
    assert [idx[k] for k in ("out.d", "out.b", "out.e", "out.back", "out.e2")] == [0, 1, 2, 3, 4]
    inp, out = e.input_array, e.output_array
    assert inp.dtype == np.float64 and inp.shape == (3,) and inp.flags.writeable and inp.flags.c_contiguous
    assert out.dtype == np.float64 and out.shape == (5,)
    inp[:] = [2.5, 0.25, 2.75]  # a nonzero boolean is true, an enumerated value is truncated
    e.execute(0)
    assert list(out) == [2.5, 1.0, 2.0, 2.5, 1.0]
    assert e.output("out.b") is True and e.output("out.e") == "col.b" and e.output("out.e2") == "col.g"
    inp[:] = [-1.0, 0.0, 0.0]
    e.execute(100)
    assert list(out) == [-1.0, 0.0, 0.0, -1.0, 2.0]
    assert e.output("out.e") == "col.r"
    # the views are the engine's memory, not copies, and keep the engine alive
    assert e.input_array is inp and np.shares_memory(e._core.input_array, inp)
    del e
    inp[0] = 1.0
    assert out[0] == -1.0


def test_array_registration_is_refused_once_the_arrays_are_fixed():
    e = Engine()
    assert e.array_input("a", D) == 0
    assert e.input_array.shape == (1,)
    assert e.array_input("b", D) == -1
    assert [d.code for d in e.diagnostics()] == ["arrays-frozen"]
    e2, _ = _typed_engine()
    assert e2.array_output("late", D) == -1
    assert e2.array_basic_behavior("late_bb", []) == (-1, [])
    assert {d.code for d in e2.diagnostics()} == {"register-after-load"}


# ------------------------------------------------------------------ native kernels

def _kernel_engine() -> tuple[Engine, dict[str, int], list[int]]:
    """One decimal output per kernel, computed from array inputs a0..a3 and the pose."""
    e = Engine()
    args = [e.array_input(f"in.a{i}", D) for i in range(4)]
    pose = [e.array_input(n, D) for n in ("in.x", "in.y", "in.h")]
    actions, outs = [], {}
    for kernel, n in ARITY.items():
        params = [Param.decimal(f"k.{kernel}.p{i}") for i in range(n)]
        assert e.native_function(f"k.{kernel}", D, kernel, params, pose if kernel.startswith("field_") else ())
        outs[kernel] = e.array_output(f"out.{kernel}", D)
        given = " ".join(f"d k.{kernel}.p{i} i in.a{i} 0" for i in range(n))
        actions.append(f"d out.{kernel} i k.{kernel} {n} {given}")
    r = e.load(f"0 0 1 root 0 1 s n s 0 {len(actions)} {' '.join(actions)} t s 1 ag root")
    assert r.ok, r.text()
    return e, outs, args + pose


def test_each_kernel_matches_its_python_reference():
    e, outs, _ = _kernel_engine()
    rng = random.Random(5)
    rows = [[rng.uniform(-3000, 3000) for _ in range(4)] + [rng.uniform(-3000, 3000), rng.uniform(-2000, 2000),
                                                             rng.uniform(-720, 720)] for _ in range(300)]
    rows += [[180, 1, 2, 3, 0, 0, 0], [-180, 5, 1, 2, 10, 10, 180], [540, -1, 0, 0, 0, 0, -180],
             [-190, 3, 3, 1, 0, 0, 90], [0, 0, 0, 0, 0, 0, 0], [5, 7, 1, -1, 5, 7, 45]]  # edges, clip with lo > hi
    for t, row in enumerate(rows):
        e.input_array[:] = row
        e.execute(t)
        for kernel, k in outs.items():
            want = REFERENCE[kernel](row[4:], *row[:ARITY[kernel]])
            assert e.output_array[k] == pytest.approx(want, rel=1e-12, abs=1e-9), (kernel, row)
            if kernel in ("normalize_deg", "field_angle_to", "field_direction_to"):
                assert -180 < e.output_array[k] <= 180


def test_kernel_misuse_is_a_diagnostic():
    e = Engine()
    x = [e.array_input(n, D) for n in POSE]
    assert not e.native_function("f.a", D, "sqrt", [Param.decimal("f.a.v")])
    assert not e.native_function("f.b", D, "min", [Param.decimal("f.b.a")])
    assert not e.native_function("f.c", D, "field_distance_to", [Param.decimal("f.c.x"), Param.decimal("f.c.y")])
    assert not e.native_function("f.d", D, "field_distance_to", [Param.decimal("f.d.x"), Param.decimal("f.d.y")],
                                 [x[0], x[1], 99])
    assert not e.native_function("f.e", D, "abs", [Param.decimal("f.e.v")], x)
    assert [d.code for d in e.diagnostics()] == ["unknown-kernel", "kernel-arity", "kernel-args", "kernel-args",
                                                 "kernel-args"]
    assert e.native_function("f.ok", D, "field_distance_to", [Param.decimal("f.ok.x"), Param.decimal("f.ok.y")], x)


# ------------------------------------------------------------------ array basic behaviors

def test_array_basic_behavior_flags_and_parameters():
    e = Engine()
    e.enumeration("foot", ["foot.left", "foot.right"])
    go = e.array_input("in.go", B)
    x = e.array_input("in.x", D)
    flag, (px, pstrong, pfoot) = e.array_basic_behavior(
        "kick", [Param.decimal("kick.x"), Param.boolean("kick.strong"), Param.enumerated("kick.foot", "foot")])
    out = e.array_output("out", D)
    assert (go, x) == (0, 1)
    assert (flag, px, pstrong, pfoot, out) == (0, 1, 2, 3, 4)
    r = e.load("0 0 1 root 0 2 idle n kicking n idle "
               "0 1 d out v 1 i i in.go 0 t kicking t idle "
               "0 2 a kick 3 d kick.x * i in.x 0 v 2 e foot kick.foot v foot.right b kick.strong v true d out v 2 "
               "i i in.go 0 t kicking t idle 1 ag root")
    assert r.ok, r.text()
    a = e.output_array
    e.input_array[:] = [1, 21]
    e.execute(0)  # idle decides to kick; the kicking state's actions run in this tick
    assert list(a) == [1, 42, 1, 1, 2]
    e.input_array[:] = [0, 5]
    e.execute(100)  # back to idle: the flag is cleared, the parameters keep their last values
    assert list(a) == [0, 42, 1, 1, 1]
    assert e.activation_tree()[0].children == []


# ------------------------------------------------------------------ the whole example

def test_array_host_runs_like_the_callback_host(soccer):
    ic, syms = soccer
    arr, cb = ArrayHost(*soccer), CallbackHost(*soccer)
    inputs = Inputs(arr, seed=11, hold=5)
    decls = {name: (kind, rest) for kind, name, rest, _ in arr.decls}
    moved, behaviors = set(), 0
    for t in range(400):
        row = inputs.next(t)
        arr.engine.input_array[:] = row
        for name, k in arr.inputs.items():
            kind, rest = decls[name]
            cb.values[name] = row[k]
            cb.symbols[name].value = bool(row[k]) if kind == "bin" else int(row[k]) if kind == "ein" else row[k]
        cb.calls.clear()
        arr.engine.execute(33 * t)
        cb.engine.execute(33 * t)
        states = arr.engine.active_states()
        assert states.tolist() == [list(s) for s in _flat_states(cb.engine)]
        moved.add(tuple(map(tuple, states.tolist())))
        for name, k in arr.outputs.items():
            kind, rest = decls[name]
            v = cb.outputs[name].value
            want = arr.elements[rest[0]].index(v) if kind == "eout" else float(v)
            assert arr.engine.output_array[k] == pytest.approx(want, rel=1e-12, abs=1e-9), (t, name)
        for name, (flag, params) in arr.behaviors.items():
            assert arr.engine.output_array[flag] == (name in cb.calls), (t, name)
            behaviors += name in cb.calls
            if name in cb.calls:
                assert list(arr.engine.output_array[params]) == pytest.approx(list(cb.calls[name]), abs=1e-9)
    # the behavior does go through many activation trees, functions and basic behaviors
    assert len(moved) > 5 and cb.function_calls > 100 and behaviors > 50


def test_active_states_and_name_tables(soccer):
    host = ArrayHost(*soccer)
    e, inputs = host.engine, Inputs(host, seed=2)
    for t in range(50):
        e.input_array[:] = inputs.next(t)
        e.execute(33 * t)
    s = e.active_states()
    assert s.dtype == np.int32 and s.ndim == 2 and s.shape[1] == 2 and len(s) > 1
    assert [tuple(x) for x in s.tolist()] == _flat_states(e)
    assert e.option_names()[s[0, 0]] == "play_soccer"
    assert len(e.state_names(int(s[0, 0]))) > s[0, 1]
    with pytest.raises(IndexError):
        e.state_names(len(e.option_names()))
    assert Engine().active_states().shape == (0, 2)


def test_execute_all_equals_per_engine_execute(soccer):
    team = [ArrayHost(*soccer) for _ in range(8)]
    alone = [ArrayHost(*soccer) for _ in range(8)]
    small, _ = _typed_engine()  # a smaller engine in the same frame: rows are wider than its arrays
    small_alone, _ = _typed_engine()
    feeds = [Inputs(h, seed=100 + i) for i, h in enumerate(team)]
    n_in = max(len(h.engine.input_array) for h in team) + 2
    n_out = max(len(h.engine.output_array) for h in team) + 3
    for t in range(200):
        rows = np.zeros((9, n_in))
        for i, f in enumerate(feeds):
            rows[i, :len(f.row)] = f.next(t)
        rows[8, :3] = [t % 7 - 3, t % 2, t % 3]
        outs = np.full((9, n_out), -7.0)
        execute_all([h.engine for h in team] + [small], 33 * t, rows, outs)
        for i, h in enumerate(alone):
            h.engine.input_array[:] = rows[i, :len(h.engine.input_array)]
            h.engine.execute(33 * t)
            n = len(h.engine.output_array)
            assert outs[i, :n].tolist() == h.engine.output_array.tolist()
            assert (outs[i, n:] == -7.0).all()
            assert team[i].engine.active_states().tolist() == h.engine.active_states().tolist()
        small_alone.input_array[:] = rows[8, :3]
        small_alone.execute(33 * t)
        assert outs[8, :5].tolist() == small_alone.output_array.tolist() and (outs[8, 5:] == -7.0).all()


def test_execute_all_checks_its_arrays(soccer):
    a, b = ArrayHost(*soccer).engine, ArrayHost(*soccer).engine
    n_in, n_out = len(a.input_array), len(a.output_array)
    good_in, good_out = np.zeros((2, n_in)), np.zeros((2, n_out))
    execute_all([a, b], 0, good_in, good_out)
    for inputs, outputs in [(np.zeros((3, n_in)), good_out), (good_in, np.zeros((1, n_out))),
                            (np.zeros((2, n_in - 1)), good_out), (good_in, np.zeros((2, n_out - 1))),
                            (np.zeros(2 * n_in), good_out)]:
        with pytest.raises(ValueError):
            execute_all([a, b], 33, inputs, outputs)
    with pytest.raises(TypeError):
        execute_all([a, b], 33, good_in, np.zeros((2, n_out), dtype=np.float32))
    with pytest.raises(TypeError):
        execute_all([a, b], 33, good_in, np.zeros((2, 2 * n_out))[:, ::2])
    with pytest.raises(TypeError):
        execute_all([a, object()], 33, good_in, good_out)


def test_execute_all_reraises_a_callback_exception():
    def broken(p):
        raise ZeroDivisionError("from the callback")

    ok, _ = _typed_engine()
    bad = Engine()
    bad.input_function("f", D, broken, [Param.decimal("f.p")])
    bad.array_output("out", D)
    assert bad.load("0 0 1 root 0 1 s n s 0 1 d out i f 1 d f.p v 1 t s 1 ag root").ok
    outs = np.zeros((2, 5))
    with pytest.raises(ZeroDivisionError, match="from the callback"):
        execute_all([ok, bad], 0, np.zeros((2, 3)), outs)
    execute_all([ok], 1, np.zeros((1, 3)), outs[:1])  # nothing left pending


def test_no_python_call_for_array_symbols(soccer):
    host = ArrayHost(*soccer)
    inputs = Inputs(host, seed=4)
    frames = np.array([inputs.next(t) for t in range(100)])
    outs = np.zeros((1, len(host.engine.output_array)))
    calls: list[str] = []

    def count(frame, event, arg):
        if event == "call":
            calls.append(frame.f_code.co_name)

    sys.setprofile(count)
    try:
        for t in range(100):
            execute_all([host.engine], 33 * t, frames[t:t + 1], outs)
    finally:
        sys.setprofile(None)
    assert calls == []
    assert outs.any()  # the behavior did run
    # the probe does see a Python input function called from a tick
    probe = Engine()
    probe.input_function("f", D, lambda p: p, [Param.decimal("f.p")])
    probe.array_output("out", D)
    assert probe.load("0 0 1 root 0 1 s n s 0 1 d out i f 1 d f.p v 1 t s 1 ag root").ok
    sys.setprofile(count)
    try:
        execute_all([probe], 0, np.zeros((1, 0)), outs)
    finally:
        sys.setprofile(None)
    assert calls == ["<lambda>"]


# ------------------------------------------------------------------ run-time state

def _run(host: ArrayHost, inputs: Inputs, ticks: range) -> list:
    trace = []
    for t in ticks:
        host.engine.input_array[:] = inputs.next(t)
        host.engine.execute(33 * t)
        trace.append((host.engine.output_array.tolist(), host.engine.active_states().tolist()))
    return trace


def test_restore_into_a_fresh_engine_continues_identically(soccer):
    a = ArrayHost(*soccer)
    feed = Inputs(a, seed=9, hold=4)
    _run(a, feed, range(150))
    blob, outputs = a.engine.save_state(), a.engine.output_array.copy()
    assert isinstance(blob, bytes) and len(blob) > 100
    rng_state = feed.rng.getstate(), feed.row.copy()
    expected = _run(a, feed, range(150, 350))

    b = ArrayHost(*soccer)
    assert b.engine.restore_state(blob)
    b.engine.output_array[:] = outputs  # the host's part of the state
    feed.rng.setstate(rng_state[0])
    feed.row[:] = rng_state[1]
    assert _run(b, feed, range(150, 350)) == expected
    assert b.engine.diagnostics() == []
    assert b.engine.save_state() == a.engine.save_state()


def test_restore_in_another_process(soccer, tmp_path):
    a = ArrayHost(*soccer)
    feed = Inputs(a, seed=21)
    _run(a, feed, range(120))
    (tmp_path / "state.bin").write_bytes(a.engine.save_state())
    np.save(tmp_path / "outputs.npy", a.engine.output_array)
    rows = [feed.next(t) for t in range(120, 220)]
    np.save(tmp_path / "rows.npy", np.array(rows))
    expected = []
    for t, row in zip(range(120, 220), rows):
        a.engine.input_array[:] = row
        a.engine.execute(33 * t)
        expected.append(a.engine.output_array.tolist() + a.engine.active_states().ravel().tolist())
    (tmp_path / "behavior.ic").write_text(soccer[0], encoding="latin-1")
    (tmp_path / "behavior.syms").write_text(soccer[1])
    script = f"""
import sys
import numpy as np
sys.path.insert(0, {str(Path(__file__).parent)!r})
from test_arrays import ArrayHost
d = {str(tmp_path)!r}
b = ArrayHost(open(d + "/behavior.ic", encoding="latin-1").read(), open(d + "/behavior.syms").read())
assert b.engine.restore_state(open(d + "/state.bin", "rb").read())
b.engine.output_array[:] = np.load(d + "/outputs.npy")
for t, row in zip(range(120, 220), np.load(d + "/rows.npy")):
    b.engine.input_array[:] = row
    b.engine.execute(33 * t)
    print(repr(b.engine.output_array.tolist() + b.engine.active_states().ravel().tolist()))
"""
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert [eval(line) for line in proc.stdout.splitlines()] == expected


def test_foreign_and_damaged_blobs_are_refused(soccer):
    host = ArrayHost(*soccer)
    _run(host, Inputs(host, seed=1), range(20))
    blob = host.engine.save_state()
    other, _ = _typed_engine()
    other.execute(0)
    before = other.save_state()
    assert not other.restore_state(blob)
    assert [d.code for d in other.diagnostics()] == ["state-mismatch"]
    for bad in (b"", b"garbage", before[:-1], before[:40], before[:-9] + bytes([before[-9] ^ 1]) + before[-8:]):
        assert not other.restore_state(bad)
        assert [d.code for d in other.diagnostics()] == ["state-corrupt"]
    assert other.save_state() == before
    assert Engine().save_state() == b""


def test_state_includes_plain_symbol_storage():
    def make():
        e = Engine()
        seen, out = e.boolean_input("in.b"), e.decimal_output("out.d")
        assert e.load("0 0 1 root 0 2 a n b n a 0 0 i i in.b 0 t b t a 0 1 d out.d + o out.d v 1 t b "
                      "1 ag root").ok
        return e, seen, out

    a, seen, out = make()
    seen.value = True
    for t in range(5):
        a.execute(100 * t)
    assert out.value == 5
    blob = a.save_state()
    b, seen_b, out_b = make()
    assert b.restore_state(blob)
    assert seen_b.value is True and out_b.value == 5
    b.execute(500)
    a.execute(500)
    assert out_b.value == out.value == 6
    assert b.activation_tree()[0].state_time == a.activation_tree()[0].state_time == 500


def test_output_symbol_reads_look_the_index_up_once():
    class Counting:
        def __init__(self, core):
            self.core, self.calls = core, 0

        def __getattr__(self, name):
            if name == "outputs":
                self.calls += 1
            return getattr(self.core, name)

    e = Engine()
    e._core = probe = Counting(e._core)
    e.enumeration("col", ["col.r", "col.g"])
    speed, mode = e.decimal_output("out.speed"), e.enumerated_output("out.mode", "col")
    assert e.load("0 0 1 root 0 1 s n s 0 2 d out.speed v 3 e out.mode v col.g t s 1 ag root").ok
    e.execute(0)
    for _ in range(50):
        assert speed.value == 3 and mode.value == "col.g" and e.output("out.speed") == 3
    assert probe.calls == 3  # one lookup per symbol / name, not one per read
