"""Binding speed: one frame of 8 soccer-example engines, per-symbol API versus arrays and execute_all.

Compiles examples/behaviors/soccer (36 plain inputs, 11 input functions with parameters, 2 basic
behaviors and 12 outputs per engine) and times frames of 8 engines, the ``soccer`` agent each:

  * per-symbol: ``Symbol.value = v`` for every input, the input functions and basic behaviors as
    Python callables, ``execute()`` and ``outputs()`` per engine;
  * arrays + execute(): array-bound symbols, native kernels, array basic behaviors,
    ``input_array[:] = row`` and ``execute()`` per engine;
  * arrays + execute_all(): the same engines, one ``execute_all()`` per frame.

Inputs change every 5 frames (pseudo-random, mostly in the playing game state); the frames are
generated before timing. Prints microseconds per frame (best of 3) and the real-time factor at 31
frames per simulated second; asserts nothing.

    python bench/binding_speed.py [--frames N]
"""
from __future__ import annotations

import argparse
import contextlib
import io
import math
import random
import sys
import tempfile
import time
from pathlib import Path

from xabsl.runtime.symbol_table import read_declarations
from xabsl.sim.robot.behavior_control import symbol_binding

REPO = Path(__file__).resolve().parents[1]
EXAMPLE = REPO / "examples" / "behaviors" / "soccer" / "agents.xabsl"
ROBOTS = 8
FRAMES_PER_S = 31
# The simulation profile's binding: which input functions are which C++ kernels.
KERNELS = {f.symbol: f.kernel for f in symbol_binding.FUNCTIONS}
POSE = symbol_binding.POSE_INPUTS


def _compile() -> tuple[str, str]:
    from xabsl.cli import main

    with tempfile.TemporaryDirectory() as tmp:
        ic, syms = Path(tmp) / "soccer.ic", Path(tmp) / "soccer.syms"
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            status = main(["compile", str(EXAMPLE), "-o", str(ic), "--symbol-table", str(syms)])
        if status != 0:
            sys.exit("binding_speed: the soccer example does not compile")
        return ic.read_text(encoding="latin-1"), syms.read_text()


def _plain_inputs(decls) -> list[tuple[str, str, list[str]]]:
    return [(kind, name, rest) for kind, name, rest, params in decls if kind in ("din", "bin", "ein") and not params]


def _frames(decls, frames: int) -> list[list[list[float]]]:
    """frames x robots x plain inputs, in declaration order."""
    enums = {name: len(rest) for kind, name, rest, _ in decls if kind == "enum"}
    inputs = _plain_inputs(decls)
    rng = random.Random(1)
    rows = [[0.0] * len(inputs) for _ in range(ROBOTS)]
    out = []
    for f in range(frames):
        if f % 5 == 0:
            for row in rows:
                for k, (kind, name, rest) in enumerate(inputs):
                    if kind == "bin":
                        row[k] = float(rng.random() < (0.03 if name in ("game.penalized", "robot.fallen") else 0.5))
                    elif name == "game.state":
                        row[k] = float(rng.choice([1, 3, 3, 3, 3]))
                    elif kind == "ein":
                        row[k] = float(rng.randrange(enums[rest[0]]))
                    else:
                        lo, hi = (-1000.0, 1000.0) if rest[0] == "-" else (float(rest[0]), float(rest[1]))
                        row[k] = rng.uniform(lo, hi)
        out.append([list(r) for r in rows])
    return out


# ------------------------------------------------------------------ the two hosts

def _normalize(a: float) -> float:
    return 180 - (180 - a) % 360


def _functions(values: dict[str, float]):
    def pose():
        return values["robot_pose.x"], values["robot_pose.y"], values["robot_pose.angle"]

    def direction(x, y):
        rx, ry, _ = pose()
        return math.degrees(math.atan2(y - ry, x - rx))

    def to_robot(x, y):
        rx, ry, rh = pose()
        dx, dy, h = x - rx, y - ry, math.radians(rh)
        return dx * math.cos(h) + dy * math.sin(h), -dx * math.sin(h) + dy * math.cos(h)

    return {
        "math.abs": abs, "math.min": min, "math.max": max, "math.clip": lambda v, lo, hi: max(lo, min(hi, v)),
        "math.distance": lambda x1, y1, x2, y2: math.hypot(x2 - x1, y2 - y1), "math.normalize": _normalize,
        "field.angle_to": lambda x, y: _normalize(direction(x, y) - pose()[2]),
        "field.direction_to": lambda x, y: _normalize(direction(x, y)),
        "field.distance_to": lambda x, y: math.hypot(x - pose()[0], y - pose()[1]),
        "field.to_robot_x": lambda x, y: to_robot(x, y)[0], "field.to_robot_y": lambda x, y: to_robot(x, y)[1],
    }


def per_symbol_engine(ic: str, decls):
    """An engine through the per-symbol API: (engine, [(symbol, converter)], the dict its functions read)."""
    from xabsl.runtime import Engine, Param, SymbolType

    e, values, bindings = Engine(), {}, []
    functions = _functions(values)
    for kind, name, rest, params in decls:
        if kind == "enum":
            e.enumeration(name, rest)
        elif kind == "din" and params:
            e.input_function(name, SymbolType.DECIMAL, functions[name], [Param.decimal(p) for p in params])
        elif kind in ("din", "bin", "ein"):
            sym = (e.decimal_input(name) if kind == "din" else e.boolean_input(name) if kind == "bin"
                   else e.enumerated_input(name, rest[0]))
            bindings.append((name, sym, {"din": float, "bin": bool, "ein": int}[kind]))
        elif kind == "dout":
            e.decimal_output(name)
        elif kind == "bout":
            e.boolean_output(name)
        elif kind == "eout":
            e.enumerated_output(name, rest[0])
        elif kind == "bb":
            e.basic_behavior(name, lambda *a: None, [Param.decimal(p) for p in params])
    assert e.load(ic).ok and e.select_agent("soccer")
    return e, bindings, values


def array_engine(ic: str, decls):
    """An engine with array-bound symbols, native kernels and array basic behaviors only."""
    from xabsl.runtime import Engine, Param, SymbolType

    types = {"din": SymbolType.DECIMAL, "bin": SymbolType.BOOLEAN, "ein": SymbolType.ENUMERATED,
             "dout": SymbolType.DECIMAL, "bout": SymbolType.BOOLEAN, "eout": SymbolType.ENUMERATED}
    e, index = Engine(), {}
    for kind, name, rest, params in decls:
        if kind == "enum":
            e.enumeration(name, rest)
    for kind, name, rest in _plain_inputs(decls):
        index[name] = e.array_input(name, types[kind], rest[0] if kind == "ein" else "")
    pose = [index[p] for p in POSE]
    for kind, name, rest, params in decls:
        if kind == "din" and params:
            kernel = KERNELS[name]
            assert e.native_function(name, SymbolType.DECIMAL, kernel, [Param.decimal(p) for p in params],
                                     pose if kernel.startswith("field_") else ())
        elif kind in ("dout", "bout", "eout"):
            e.array_output(name, types[kind], rest[0] if kind == "eout" else "")
        elif kind == "bb":
            e.array_basic_behavior(name, [Param.decimal(p) for p in params])
    assert e.load(ic).ok and e.select_agent("soccer")
    return e


# ------------------------------------------------------------------ timing

def _best(make, repeats: int = 3) -> float:
    """Best time of `make()()`: fresh engines for every repeat, only the frames timed."""
    best = math.inf
    for _ in range(repeats):
        run = make()
        t0 = time.perf_counter()
        run()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=2000)
    args = parser.parse_args()
    sys.path.insert(0, str(REPO))
    import numpy as np

    from xabsl.runtime import execute_all

    ic, syms = _compile()
    decls = read_declarations(syms)
    frames = _frames(decls, args.frames)
    matrix = np.array(frames)  # frames x robots x inputs
    n_inputs = matrix.shape[2]

    def per_symbol():
        hosts = [per_symbol_engine(ic, decls) for _ in range(ROBOTS)]

        def run():
            for f, rows in enumerate(frames):
                now = 33 * f
                for (e, bindings, values), row in zip(hosts, rows):
                    for (name, sym, conv), v in zip(bindings, row):
                        sym.value = conv(v)
                        values[name] = v
                    e.execute(now)
                    e.outputs()
        return run

    def arrays_execute():
        engines = [array_engine(ic, decls) for _ in range(ROBOTS)]
        views = [(e.input_array, e.output_array) for e in engines]

        def run():
            for f in range(len(frames)):
                now, frame = 33 * f, matrix[f]
                for i, (e, (inp, out)) in enumerate(zip(engines, views)):
                    inp[:] = frame[i]
                    e.execute(now)
                    out.copy()
        return run

    def arrays_execute_all():
        engines = [array_engine(ic, decls) for _ in range(ROBOTS)]
        outputs = np.zeros((ROBOTS, max(len(e.output_array) for e in engines)))

        def run():
            for f in range(len(frames)):
                execute_all(engines, 33 * f, matrix[f], outputs)
        return run

    n = len(frames)
    print(f"binding_speed: {ROBOTS} engines of the soccer example ({n_inputs} plain inputs each), "
          f"{n} frames, best of 3")
    for label, make in (("per-symbol set_input + outputs()", per_symbol),
                        ("arrays + execute() per engine", arrays_execute),
                        ("arrays + execute_all()", arrays_execute_all)):
        us = _best(make) / n * 1e6
        print(f"  {label:34s} {us:9.1f} us/frame  ({1e6 / (FRAMES_PER_S * us):7.0f}x real time at "
              f"{FRAMES_PER_S} frames/s)")


if __name__ == "__main__":
    main()
