"""``xabsl run --explain``: a run of the trace driver told for people instead of for diff.

The engine runs exactly as for the trace (same intermediate code, random input model, seed, hold
and clock), but only the ticks where the behavior did something new are printed: options that
started, stopped or changed state (or arguments), basic behaviors that changed, and output symbols
that changed, each with the plain input symbols that changed since the tick before. A legend opens
the report; a table of the states each option was in closes it. Given the behavior's sources
(`--source`, which must compile to the same intermediate code), each state change names the
decision-tree leaf that chose it by its `decision_paths` id, the id its node has in the IDE's and
the documentation's decision-tree graphs.

The plain inputs' values are computed from the symbol table with the input model of the trace
format (the engine's random host draws the same numbers and does not expose them); input
functions are left out, since their value depends on the arguments of each call.
"""
from __future__ import annotations

import textwrap
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, TextIO

from xabsl.runtime.engine import ActivationNode, Engine, format_number
from xabsl.runtime.symbol_table import read_declarations
from xabsl.runtime.trace import ExitStatus, fnv1a64, mix, open_run

_MASK = (1 << 64) - 1
_GOLDEN = 0x9E3779B97F4A7C15  # the splitmix64 increment
TICK_MS = 33  # the trace format's clock: tick t is at 33 * t ms
WIDTH = 100


@dataclass
class _PlainInput:
    """A plain (parameterless) input symbol of the symbol table and its generator state."""

    name: str
    kind: str  # "din", "bin" or "ein"
    low: float = -1000.0
    high: float = 1000.0
    elements: tuple[str, ...] = ()
    state: int = 0
    draw: int = 0

    def value(self) -> str:
        if self.kind == "bin":
            return "1" if self.draw >> 63 else "0"
        if self.kind == "ein":
            return self.elements[(self.draw >> 32) % len(self.elements)] if self.elements else "#0"
        return readable_number(self.low + (self.high - self.low) * ((self.draw >> 32) % 1001) / 1000.0)


class RandomInputs:
    """The values of the plain input symbols under the trace format's seeded input model."""

    def __init__(self, syms: str, seed: int, hold: int) -> None:
        self.hold = hold
        enums: dict[str, tuple[str, ...]] = {}
        self.inputs: list[_PlainInput] = []
        for kind, name, rest, params in read_declarations(syms):
            if kind == "enum":
                enums[name] = tuple(rest)
            elif kind in ("din", "bin", "ein") and not params:
                symbol = _PlainInput(name, kind, state=fnv1a64(name) ^ ((seed * _GOLDEN) & _MASK))
                if kind == "ein":
                    symbol.elements = enums.get(rest[0], ())
                elif kind == "din" and rest[:2] != ["-", "-"]:
                    try:
                        symbol.low, symbol.high = float(rest[0]), float(rest[1])
                    except (ValueError, IndexError):
                        pass  # a range that is not numeric counts as none, as in the engine
                self.inputs.append(symbol)

    def advance(self, tick: int) -> dict[str, str]:
        """Draws the values of tick ``tick`` (call once per tick, in order) and returns them by name."""
        if tick % self.hold == 0:
            for symbol in self.inputs:
                symbol.state = (symbol.state + _GOLDEN) & _MASK
                symbol.draw = mix(symbol.state)
        return {symbol.name: symbol.value() for symbol in self.inputs}


@dataclass(frozen=True)
class _Tick:
    """What the behavior did in one tick, in printable form."""

    options: dict[str, tuple[str, str]]  # option (by call path) -> (state, arguments)
    decided: dict[str, tuple[str, int]]  # option (by call path) -> (state the decision ran in, leaf)
    behaviors: tuple[str, ...]
    outputs: dict[str, str]


def readable_number(value: float) -> str:
    """A decimal for reading: six significant digits (the trace keeps every digit)."""
    return format_number(float(f"{value:.6g}"))


def _text(value) -> str:
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, float):
        return readable_number(value)
    return str(value)


def _arguments(node: ActivationNode) -> str:
    return ", ".join(f"{name.rsplit('.', 1)[-1]}={_text(v)}" for name, v in node.parameters.items())


def _observe(engine: Engine) -> _Tick:
    options: dict[str, tuple[str, str]] = {}
    decided: dict[str, tuple[str, int]] = {}
    behaviors: list[str] = []

    def walk(node: ActivationNode, path: str) -> None:
        if node.kind == "option":
            key = f"{path}/{node.name}" if path else node.name
            while key in options:  # the same option called twice from one state
                key += "'"
            options[key] = (node.state or "", _arguments(node))
            decided[key] = (node.previous_state or "", node.decision_leaf if node.decision_leaf is not None else -1)
            for child in node.children:
                walk(child, key)
        else:
            behaviors.append(f"{node.name}({_arguments(node)})")

    for root in engine.activation_tree():
        walk(root, "")
    return _Tick(options, decided, tuple(behaviors), {n: _text(v) for n, v in engine.outputs().items()})


def _option_label(key: str, arguments: str) -> str:
    name = key.rsplit("/", 1)[-1]
    return f"{name}({arguments})" if arguments else name


def _changes(before: dict[str, str], after: dict[str, str]) -> list[str]:
    return [f"{n}={v} (was {before[n]})" if n in before else f"{n}={v}"
            for n, v in after.items() if before.get(n) != v]


LeafNamer = Callable[[str, str, int], "str | None"]
"""`(option, state the decision ran in, engine leaf index) -> leaf id` (or None)."""


def _describe(previous: _Tick | None, now: _Tick, leaf_name: LeafNamer | None = None) -> list[tuple[str, str]]:
    """(tag, text) lines for what changed from ``previous`` to ``now``; state changes name the
    leaf that chose them when ``leaf_name`` is given."""
    lines: list[tuple[str, str]] = []
    old_options = previous.options if previous else {}
    for key, (state, arguments) in now.options.items():
        if key not in old_options:
            lines.append(("start", f"{_option_label(key, arguments)}:{state}"))
            continue
        old_state, old_arguments = old_options[key]
        if state != old_state:
            name = key.rsplit("/", 1)[-1]
            leaf = leaf_name(name, *now.decided[key]) if leaf_name is not None else None
            lines.append(("state", f"{name}: {old_state} -> {state}" + (f" (leaf {leaf})" if leaf else "")))
        if arguments != old_arguments:
            lines.append(("args", f"{key.rsplit('/', 1)[-1]}({arguments}) (was {old_arguments})"))
    for key in old_options:
        if key not in now.options:
            lines.append(("stop", key.rsplit("/", 1)[-1]))
    if previous is None or now.behaviors != previous.behaviors:
        lines.append(("bb", "; ".join(now.behaviors) or "(none)"))
    for change in _changes(previous.outputs if previous else {}, now.outputs):
        lines.append(("out", change))
    return lines


def _legend(hold: int, leaves: bool) -> str:
    inputs = "new every tick" if hold == 1 else f"new every {hold} ticks"
    leaf = ("  state ... (leaf L)    L: the decision-tree leaf that chose the state (its node id in the\n"
            "                        decision-tree graph: c common tree, s the state's tree, t then, e else)\n"
            if leaves else "")
    return f"""\
legend
  tick T (N ms)         a tick in which the behavior did something new (quiet ticks are left out)
  in    name=v (was w)  plain input symbols that changed since the tick before ({inputs});
                        input functions are left out (their value depends on the arguments)
  start option:state    an option that runs and did not run the tick before, with its state
  state option: a -> b  an option that changed its active state
{leaf}  args  option(p=v)     an option that runs with other arguments than the tick before
  stop  option          an option that ran the tick before and does not now
  bb    name(p=v); ...  the basic behaviors run in this tick, when they differ from the tick before
  out   name=v (was w)  output symbols whose value changed
  decimals are shown to six significant digits
"""


def _wrapped(tag: str, items: list[str]) -> list[str]:
    """One tagged line per item, or (inputs and outputs, often many) the items filled into lines."""
    if tag not in ("in", "out"):
        return [f"  {tag:<5} {item}" for item in items]
    # No-break spaces inside an item keep "x=1 (was 2)" on one line; textwrap breaks only at spaces.
    lines = textwrap.wrap(", ".join(item.replace(" ", "\u00a0") for item in items), WIDTH,
                          initial_indent=f"  {tag:<5} ", subsequent_indent=" " * 8, break_on_hyphens=False)
    return [line.replace("\u00a0", " ") for line in lines]


def _grouped(lines: list[tuple[str, str]]) -> list[str]:
    out: list[str] = []
    tags: list[str] = []
    for tag, _ in lines:
        if tag not in tags:
            tags.append(tag)
    for tag in tags:
        out += _wrapped(tag, [text for t, text in lines if t == tag])
    return out


def _leaf_namer(source: str, ic: str, err: TextIO) -> LeafNamer | ExitStatus:
    """Leaf ids from the behavior's sources, which must compile to the intermediate code `ic`."""
    from xabsl.compiler import compile_project
    from xabsl.compiler.backends.ic import emit_ic
    from xabsl.compiler.decision_paths import leaf_id

    result = compile_project(Path(source))
    if result.has_errors:
        print(f"xabsl run: --source {source} has errors (see xabsl check)", file=err)
        return ExitStatus.BAD_ARGUMENTS
    try:
        same = emit_ic(result.model) == Path(ic).read_bytes().decode("utf-8", "replace")
    except OSError as exc:
        print(f"xabsl run: cannot read {ic}: {exc.strerror}", file=err)
        return ExitStatus.BAD_ARGUMENTS
    if not same:
        print(f"xabsl run: --source {source} does not compile to {ic}", file=err)
        return ExitStatus.BAD_ARGUMENTS
    return lambda option, state, index: leaf_id(result.model, option, state, index)


def run_explained(ic: str, syms: str | None, agent: str | None, ticks: int, seed: int, hold: int,
                  out: TextIO, err: TextIO, source: str | None = None) -> int:
    """Runs the driver like :func:`xabsl.runtime.trace.run_trace` and prints the readable report;
    returns the same exit statuses. With `source` (the behavior's agents file) state changes name
    the decision-tree leaf that chose them."""
    if ticks < 0 or hold < 1:
        print("xabsl run: --ticks must be >= 0 and --hold >= 1", file=err)
        return ExitStatus.BAD_ARGUMENTS
    leaf_name = None
    if source is not None:
        leaf_name = _leaf_namer(source, ic, err)
        if isinstance(leaf_name, ExitStatus):
            return leaf_name
    loaded = open_run(ic, syms, agent, seed, hold, err)
    if isinstance(loaded, ExitStatus):
        return loaded
    engine = loaded.engine
    inputs = RandomInputs(loaded.syms_text, seed & _MASK, hold)
    out.write(f"xabsl run --explain: agent {engine.selected_agent} of {ic}, {ticks} ticks of {TICK_MS} ms, "
              f"seed {seed}, hold {hold}\n\n{_legend(hold, leaf_name is not None)}\n")
    previous: _Tick | None = None
    previous_inputs: dict[str, str] = {}
    ticks_in_state: dict[str, Counter] = {}
    transitions: Counter = Counter()
    shown = 0
    for t in range(ticks):
        engine.begin_tick(t)
        values = inputs.advance(t)
        engine.prepare_incoming_messages()
        engine.execute((TICK_MS * t) & 0xFFFFFFFF)
        for d in engine.diagnostics():
            print(d.text, file=err)
        now = _observe(engine)
        for key, (state, _) in now.options.items():
            name = key.rsplit("/", 1)[-1]
            ticks_in_state.setdefault(name, Counter())[state] += 1
            if previous and key in previous.options and previous.options[key][0] != state:
                transitions[name] += 1
        lines = _describe(previous, now, leaf_name)
        if lines:
            shown += 1
            out.write(f"tick {t} ({TICK_MS * t} ms)\n")
            inputs_lines = [("in", change) for change in _changes(previous_inputs, values)]
            out.write("\n".join(_grouped(inputs_lines + lines)) + "\n")
        previous, previous_inputs = now, values
    out.write(f"\n{ticks} ticks, {shown} with something new\n")
    if ticks_in_state:
        out.write("options (state changes; ticks in each state):\n")
        width = max(len(name) for name in ticks_in_state)
        for name, states in ticks_in_state.items():
            spent = ", ".join(f"{state} {n}" for state, n in states.most_common())
            out.write(f"  {name:<{width}}  {transitions[name]:>4}  {spent}\n")
    return ExitStatus.RUNTIME_ERROR if engine.runtime_error_count else ExitStatus.OK
