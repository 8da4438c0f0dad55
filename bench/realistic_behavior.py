"""A benchmark behavior shaped like a real team's: intermediate code and its symbol table.

The synthetic behavior of bench/synthetic.py is a binary tree of small options with a few plain
inputs; a real behavior is not. This one has the proportions of a 102-option RoboCup behavior:
26 agents (one main agent, the rest test and demo agents over shared subtrees), options five
levels deep with two to five states each and fan-out from shared sub-options, 156 decimal, 35
boolean and 13 enumerated inputs (a third of the decimal ones input functions with one to three
parameters), 38 decimal, 9 boolean and 12 enumerated outputs, basic behaviors with parameters, and
decision trees that compare enumerations, timers, option parameters and input functions. The main
agent runs about nine options per tick. Deterministic: the same seed gives the same files.

    python bench/realistic_behavior.py DIR        # writes DIR/realistic.ic and DIR/realistic.syms
"""
from __future__ import annotations

import argparse
import random
from pathlib import Path

# Option counts per level: 26 roots (one per agent), then the shared subtrees.
LEVELS = (26, 10, 18, 24, 24)
ENUMS = {f"e{k}": [f"e{k}.v{j}" for j in range(3 + k % 6)] for k in range(8)}


class _Behavior:
    def __init__(self, seed: int) -> None:
        self.rng = random.Random(seed)
        r = self.rng
        self.enum_names = sorted(ENUMS)
        self.dec_in = [f"in.d{i}" for i in range(104)]
        self.dec_fn = {f"fn.d{i}": [f"fn.d{i}.p{j}" for j in range(1 + i % 3)] for i in range(52)}
        self.bool_in = [f"in.b{i}" for i in range(30)]
        self.bool_fn = {f"fn.b{i}": [f"fn.b{i}.p{j}" for j in range(1 + i % 2)] for i in range(5)}
        self.enum_in = {f"in.e{i}": self.enum_names[i % 8] for i in range(13)}
        self.dec_out = [f"out.d{i}" for i in range(38)]
        self.bool_out = [f"out.b{i}" for i in range(9)]
        self.enum_out = {f"out.e{i}": self.enum_names[i % 8] for i in range(12)}
        self.behaviors = {f"skill{i}": [f"skill{i}.p{j}" for j in range(2 + i % 3)] for i in range(10)}
        # Options by level; each has decimal parameters and (some) an enumerated one.
        self.levels: list[list[str]] = []
        n = 0
        for size in LEVELS:
            self.levels.append([f"opt{n + i:03d}" for i in range(size)])
            n += size
        self.params: dict[str, list[tuple[str, str]]] = {}
        for depth, level in enumerate(self.levels):
            for o in level:
                ps = [("d", f"{o}.x{j}") for j in range(0 if depth == 0 else r.randint(1, 3))]
                if depth >= 2 and r.random() < 0.4:
                    ps.append(("e", f"{o}.mode"))
                self.params[o] = ps
        self.param_enum = {o: self.enum_names[int(o[3:]) % 8] for o in self.params}
        # Below the roots every option has one parent (its children are its own), so no option can
        # be reached twice in a tick; the roots share the first level.
        self.children: dict[str, list[str]] = {o: list(self.levels[1]) for o in self.levels[0]}
        for depth in range(1, len(self.levels)):
            parents, kids = self.levels[depth], self.levels[depth + 1] if depth + 1 < len(self.levels) else []
            for o in parents:
                self.children[o] = []
            for k, child in enumerate(kids):
                self.children[parents[k % len(parents)]].append(child)

    # ------------------------------------------------------------ expressions
    def dexp(self, option: str, depth: int = 0) -> str:
        r = self.rng
        params = [p for t, p in self.params[option] if t == "d"]
        choice = r.random()
        if depth >= 2 or choice < 0.25:
            return f"i {r.choice(self.dec_in)} 0"
        if choice < 0.45:
            return self.call_fn(option, depth)
        if choice < 0.55 and params:
            return f"p {r.choice(params)}"
        if choice < 0.65:
            return f"v {r.randint(-500, 500)}"
        if choice < 0.72:
            return "s"
        if choice < 0.85:
            return f"{r.choice('+-*')} {self.dexp(option, depth + 1)} {self.dexp(option, depth + 1)}"
        return f"q {self.bexp(option, depth + 1)} {self.dexp(option, depth + 1)} {self.dexp(option, depth + 1)}"

    def call_fn(self, option: str, depth: int) -> str:
        name = self.rng.choice(sorted(self.dec_fn))
        args = " ".join(f"d {p} {self.dexp(option, depth + 1)}" for p in self.dec_fn[name])
        return f"i {name} {len(self.dec_fn[name])} {args}"

    def bexp(self, option: str, depth: int = 0) -> str:
        r = self.rng
        choice = r.random()
        if depth >= 2 or choice < 0.2:
            return f"i {r.choice(self.bool_in)} 0"
        if choice < 0.3:
            name = r.choice(sorted(self.bool_fn))
            args = " ".join(f"d {p} {self.dexp(option, depth + 1)}" for p in self.bool_fn[name])
            return f"i {name} {len(self.bool_fn[name])} {args}"
        if choice < 0.5:
            sym = r.choice(sorted(self.enum_in))
            elements = ENUMS[self.enum_in[sym]]
            return f"c i {sym} 0 v {r.choice(elements)}"
        if choice < 0.75:
            op = r.choice("<>lg")
            return f"{op} {self.dexp(option, depth + 1)} v {r.randint(-800, 800)}"
        if choice < 0.85:
            return f"> s v {r.choice((200, 500, 1000, 2000, 3000))}"
        if choice < 0.95:
            n = r.randint(2, 3)
            return f"{r.choice('&|')} {n} " + " ".join(self.bexp(option, depth + 1) for _ in range(n))
        return f"! {self.bexp(option, depth + 1)}"

    def eexp(self, enumeration: str, option: str) -> str:
        r = self.rng
        sources = [s for s, e in self.enum_in.items() if e == enumeration]
        if sources and r.random() < 0.3:
            return f"i {r.choice(sources)} 0"
        return f"v {r.choice(ENUMS[enumeration])}"

    # ------------------------------------------------------------ options
    def plist(self, callee: str, caller: str) -> str:
        items = []
        for t, p in self.params[callee]:
            if t == "d":
                items.append(f"d {p} {self.dexp(caller, 1)}")
            else:
                en = self.param_enum[callee]
                items.append(f"e {en} {p} {self.eexp(en, caller)}")
        return f"{len(items)} " + " ".join(items)

    def option(self, depth: int, name: str) -> list[str]:
        r = self.rng
        states = [f"st{j}" for j in range(r.randint(2, 5))]
        children = self.children[name]
        out = [str(len(states)), *[f"{s} n" for s in states], "", states[0]]
        for j, state in enumerate(states):
            actions: list[str] = []
            for _ in range(r.randint(2, 5)):
                kind = r.random()
                if kind < 0.55:
                    actions.append(f"d {r.choice(self.dec_out)} {self.dexp(name)}")
                elif kind < 0.7:
                    actions.append(f"b {r.choice(self.bool_out)} {self.bexp(name)}")
                else:
                    sym = r.choice(sorted(self.enum_out))
                    actions.append(f"e {sym} {self.eexp(self.enum_out[sym], name)}")
            if children:
                # Options call one of their sub-options per state, some a second one, so about
                # nine options run per tick; options without sub-options call a basic behavior.
                calls = 2 if depth in (1, 2) and j <= 1 and len(children) > 1 else 1
                for child in r.sample(children, calls):
                    actions.append(f"o {child} {self.plist(child, name)}")
            else:
                skill = r.choice(sorted(self.behaviors))
                args = " ".join(f"d {p} {self.dexp(name, 1)}" for p in self.behaviors[skill])
                actions.append(f"a {skill} {len(self.behaviors[skill])} {args}")
            target = "1" if j == len(states) - 1 else "0"
            out += [target, str(len(actions)), *actions, self.decision(name, states, j, depth)]
        return out + ["", "", ""]

    def decision(self, option: str, states: list[str], j: int, depth: int) -> str:
        r = self.rng
        text = ""
        for _ in range(r.randint(2, 4)):
            condition = self.bexp(option)
            if depth < len(self.levels) - 1 and r.random() < 0.2:
                condition = "t"  # action_done
            text += f"i {condition} t {r.choice(states)} "
        return text + f"t {states[j]}"

    def ic(self) -> str:
        options = [o for level in self.levels for o in level]
        lines = ["// Intermediate code for the agents of Realistic Benchmark", "", "0", "0", "", str(len(options))]
        for o in sorted(options, key=str.lower):
            decl = " ".join(f"d {p}" if t == "d" else f"e {self.param_enum[o]} {p}" for t, p in self.params[o])
            lines.append(f"{o} {len(self.params[o])}" + (f" {decl}" if decl else ""))
        lines.append("")
        by_name = {o: d for d, level in enumerate(self.levels) for o in level}
        for o in sorted(options, key=str.lower):
            lines += self.option(by_name[o], o)
        agents = [(f"agent{i:02d}", root) for i, root in enumerate(self.levels[0])]
        lines += [str(len(agents)), " ".join(f"{a} {root}" for a, root in agents)]
        return "\r\n".join(lines) + "\r\n"

    def syms(self) -> str:
        lines = [f"enum {e} {' '.join(ENUMS[e])}" for e in self.enum_names]
        lines += [f"din {s} -1000 1000" for s in self.dec_in]
        for s, ps in self.dec_fn.items():
            lines += [f"din {s} -1000 1000", *[f"pd {p}" for p in ps]]
        lines += [f"bin {s}" for s in self.bool_in]
        for s, ps in self.bool_fn.items():
            lines += [f"bin {s}", *[f"pd {p}" for p in ps]]
        lines += [f"ein {e} {s}" for s, e in self.enum_in.items()]
        lines += [f"dout {s}" for s in self.dec_out] + [f"bout {s}" for s in self.bool_out]
        lines += [f"eout {e} {s}" for s, e in self.enum_out.items()]
        for b, ps in self.behaviors.items():
            lines += [f"bb {b}", *[f"pd {p}" for p in ps]]
        return "\n".join(lines) + "\n"


def write_realistic_behavior(directory: Path, seed: int = 7) -> tuple[Path, Path]:
    """Writes realistic.ic and realistic.syms into `directory`; returns their paths."""
    behavior = _Behavior(seed)
    directory.mkdir(parents=True, exist_ok=True)
    ic, syms = directory / "realistic.ic", directory / "realistic.syms"
    ic.write_bytes(behavior.ic().encode("ascii"))
    syms.write_text(behavior.syms(), encoding="ascii")
    return ic, syms


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("directory", type=Path)
    parser.add_argument("--seed", type=int, default=7)
    args = parser.parse_args()
    ic, syms = write_realistic_behavior(args.directory, args.seed)
    print(f"wrote {ic} ({ic.stat().st_size} bytes) and {syms}")


if __name__ == "__main__":
    main()
