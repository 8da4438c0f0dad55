"""The trace driver of the trace-format spec, running the engine through the binding.

The pseudo-random input model is the C++ one shared with ``xabsl-run``
(:meth:`Engine.use_random_host`); the trace lines, the summary and its checksum
are produced here from the binding's activation tree and output symbols, so
identical traces from both drivers check the binding's debug API too.
"""
from __future__ import annotations

import struct
import time
from dataclasses import dataclass
from enum import IntEnum
from pathlib import Path
from typing import TextIO

from xabsl.runtime.engine import Engine, SymbolType, format_number

_MASK = (1 << 64) - 1


class ExitStatus(IntEnum):
    """Exit statuses of the trace driver (same as ``xabsl-run``)."""

    OK = 0
    BAD_ARGUMENTS = 2  # also an unreadable file
    LOAD_FAILED = 3
    UNKNOWN_AGENT = 4
    RUNTIME_ERROR = 5


def mix(z: int) -> int:
    """splitmix64 finalizer."""
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK
    return z ^ (z >> 31)


def fnv1a64(s: str) -> int:
    h = 0xCBF29CE484222325
    for b in s.encode():
        h = ((h ^ b) * 0x100000001B3) & _MASK
    return h


def default_syms_path(ic: str) -> str:
    """The ``--ic`` path with its extension replaced by ``.syms``."""
    return str(Path(ic).with_suffix(".syms"))


class _Formatter:
    """Formats ticks of one loaded engine; caches the static descriptions."""

    def __init__(self, engine: Engine) -> None:
        self.core = engine._core
        self.options = [self.core.option_info(i) for i in range(self.core.option_count())]
        self.behaviors = [self.core.basic_behavior_info(i) for i in range(self.core.basic_behavior_count())]
        for o in self.options:
            # trace order: decimal, boolean, enumerated parameters, each in declaration order
            o["trace_order"] = [i for t in (SymbolType.DECIMAL, SymbolType.BOOLEAN, SymbolType.ENUMERATED)
                                for i, p in enumerate(o["parameters"]) if p[1] == t]
        self.enum_names: dict[tuple[int, int], str] = {}

    def value(self, type_, enumeration: int, v) -> str:
        if type_ == SymbolType.DECIMAL:
            return format_number(v)
        if type_ == SymbolType.BOOLEAN:
            return "1" if v else "0"
        key = (enumeration, v)
        name = self.enum_names.get(key)
        if name is None:
            name = self.core.element_name(enumeration, v)
            name = name if name is not None else f"#{v}"
            self.enum_names[key] = name
        return name

    def line(self, tick: int) -> str:
        flat = self.core.activation_tree()
        children: list[list[int]] = [[] for _ in flat]
        roots = []
        for i, d in enumerate(flat):
            (roots if d["parent"] < 0 else children[d["parent"]]).append(i)

        def node(i: int) -> str:
            d = flat[i]
            if d["kind"] != "option":
                return "@" + d["name"]
            o = self.options[d["index"]]
            s = d["name"]
            if o["parameters"]:
                ps = o["parameters"]
                s += "(" + ",".join(f"{ps[j][0]}={self.value(ps[j][1], ps[j][2], d['values'][j])}"
                                    for j in o["trace_order"]) + ")"
            s += ":" + d["state"]
            if children[i]:
                s += "{" + ",".join(node(c) for c in children[i]) + "}"
            return s

        tree = ",".join(node(r) for r in roots)
        bbs = []
        for d in flat:
            if d["kind"] == "option":
                continue
            ps = self.behaviors[d["index"]]["parameters"]
            bbs.append(d["name"] + "(" + ",".join(f"{p[0]}={self.value(p[1], p[2], v)}"
                                                  for p, v in zip(ps, d["values"])) + ")")
        outs = "".join(f" {n}={self.value(t, e, v)}" for n, t, e, v, _ in self.sorted_outputs())
        return f"{tick} | {tree} | {';'.join(bbs)} |{outs}"

    def sorted_outputs(self):
        return sorted(self.core.outputs(), key=lambda o: o[0].encode())

    def checksum(self, c: int) -> int:
        for d in self.core.activation_tree():  # pre-order = the spec's recursive order
            if d["kind"] == "option":
                c = mix(c ^ fnv1a64(d["name"]))
                c = mix(c ^ fnv1a64(d["state"]))
            else:
                c = mix(c ^ fnv1a64(d["name"]) ^ 0x5BD1E995)
        for _n, t, _e, v, _ in self.sorted_outputs():
            if t == SymbolType.DECIMAL:
                x = struct.unpack("<Q", struct.pack("<d", v))[0]
            elif t == SymbolType.BOOLEAN:
                x = 1 if v else 0
            else:
                x = v & _MASK
            c = mix(c ^ x)
        return c


@dataclass
class LoadedRun:
    """An engine with the input model of the trace format, loaded and with its agent selected."""

    engine: Engine
    syms_path: str
    syms_text: str
    load_ms: float


def expected_digest(ic: str) -> str | None:
    """The digest in ``IC.sha256`` beside the intermediate code (``sha256sum`` format, as
    ``xabsl compile`` writes it); "" when there is no such file, None when it is malformed."""
    try:
        text = Path(ic + ".sha256").read_text(encoding="ascii")
    except FileNotFoundError:
        return ""
    except (OSError, UnicodeDecodeError):
        return None
    words = text.split()
    if not words or len(words[0]) != 64 or any(c not in "0123456789abcdefABCDEF" for c in words[0]):
        return None
    return words[0]


def open_run(ic: str, syms: str | None, agent: str | None, seed: int, hold: int,
             err: TextIO) -> LoadedRun | ExitStatus:
    """Reads and loads ``ic`` against the random host of ``syms`` (default: beside ``ic``) and
    selects ``agent``; problems are reported on ``err`` and returned as the exit status."""
    syms = syms or default_syms_path(ic)
    try:
        ic_text = Path(ic).read_bytes().decode("latin-1")
        syms_text = Path(syms).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        print(f"xabsl run: cannot read {e.filename or syms}: {e}", file=err)
        return ExitStatus.BAD_ARGUMENTS
    engine = Engine()
    try:
        engine.use_random_host(syms_text, seed & _MASK, hold)
    except ValueError as e:
        print(f"xabsl run: {syms}: {e}", file=err)
        return ExitStatus.BAD_ARGUMENTS
    for d in engine.diagnostics():
        print(d.text, file=err)
    digest = expected_digest(ic)
    if digest is None:
        print(f"xabsl run: {ic}.sha256 is not a SHA-256 digest file", file=err)
        return ExitStatus.BAD_ARGUMENTS
    t0 = time.perf_counter()
    result = engine.load(ic_text, sha256=digest)
    load_ms = (time.perf_counter() - t0) * 1000
    if not result.ok:
        for d in result.diagnostics:
            print(d.text, file=err)
        print(f"xabsl run: {ic} does not load", file=err)
        return ExitStatus.LOAD_FAILED
    if agent and not engine.select_agent(agent):
        print(f"xabsl run: unknown agent '{agent}'; known agents: {' '.join(engine.agents())}", file=err)
        return ExitStatus.UNKNOWN_AGENT
    return LoadedRun(engine, syms, syms_text, load_ms)


def run_trace(ic: str, syms: str | None, agent: str | None, ticks: int, seed: int, hold: int, summary: bool,
              out: TextIO, err: TextIO) -> int:
    """Runs the trace driver and returns its exit status (see :class:`ExitStatus`)."""
    if ticks < 0 or hold < 1:
        print("xabsl run: --ticks must be >= 0 and --hold >= 1", file=err)
        return ExitStatus.BAD_ARGUMENTS
    loaded = open_run(ic, syms, agent, seed, hold, err)
    if isinstance(loaded, ExitStatus):
        return loaded
    engine, syms, load_ms = loaded.engine, loaded.syms_path, loaded.load_ms
    fmt = _Formatter(engine)
    core = engine._core
    if not summary:
        out.write(f"# xabsl run ic={ic} syms={syms} agent={engine.selected_agent} ticks={ticks} seed={seed} "
                  f"hold={hold}\n")
    c = 0xC0FFEE
    r0 = time.perf_counter()
    for t in range(ticks):
        core.begin_tick(t)
        core.prepare_incoming_messages()
        core.execute((33 * t) & 0xFFFFFFFF)
        for d in engine.diagnostics():
            print(d.text, file=err)
        if summary:
            c = fmt.checksum(c)
        else:
            out.write(fmt.line(t) + "\n")
    run_s = time.perf_counter() - r0
    if summary:
        tps = ticks / run_s if run_s > 0 else 0.0
        out.write(f"summary ticks={ticks} seed={seed} load_ms={load_ms:.3f} run_s={run_s:.6f} "
                  f"ticks_per_s={tps:.1f} checksum={c:016x}\n")
    return ExitStatus.RUNTIME_ERROR if engine.runtime_error_count else ExitStatus.OK
