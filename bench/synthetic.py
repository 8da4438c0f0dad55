"""Generates a synthetic behavior the size of a real team's (120 options, about 10,000 lines).

Used by the benchmarks. The behavior is valid (0 errors, 0 warnings): option i calls options
2i+1 and 2i+2, so every option is reachable from the agent and there are no cycles; every state
is reachable; symbols, enumerations, input functions and basic behaviors are spread over several
included namespace files.

    python bench/synthetic.py DIR [--options N]
"""
from __future__ import annotations

import argparse
import random
from pathlib import Path

ENUMS = {f"mode{k}": [f"m{k}_{j}" for j in range(6)] for k in range(6)}


def _symbols(k: int) -> str:
    lines = [f'/** Synthetic symbols, part {k}. */', f'namespace synthetic_symbols_{k}("Synthetic Symbols {k}") {{']
    for name, elements in ENUMS.items():
        if int(name[4:]) % 3 == k:
            lines += [f"  /** Enumeration {name}. */", f"  enum {name} {{ {', '.join(elements)} }};",
                      f"  /** Input of enumeration {name}. */", f"  enum {name} input in.{name};",
                      f"  /** Output of enumeration {name}. */", f"  enum {name} output out.{name};"]
    for i in range(40):
        lines += [f"  /** Decimal input {k}.{i}. */", f'  float input in.d{k}_{i} [-1000..1000] "mm";',
                  f"  /** Boolean input {k}.{i}. */", f"  bool input in.b{k}_{i};"]
    for i in range(10):
        lines += [f"  /** Decimal output {k}.{i}. */", f'  float output out.d{k}_{i} [-500..500] "mm/s";']
    lines += [f"  /** A function {k}. */", f'  float input fn{k} "mm" (', "    /** x */", "    float x;",
              "    /** y */", "    float y;", "  );", f"  /** A constant {k}. */", f'  float const limit{k} = {k * 100 + 50} "mm";']
    lines.append("}")
    return "\n".join(lines) + "\n"


def _behaviors() -> str:
    lines = ['/** Synthetic basic behaviors. */', 'namespace synthetic_behaviors("Synthetic Basic Behaviors") {']
    for i in range(8):
        lines += [f"  /** Basic behavior {i}. */", f"  behavior skill{i} {{", "    /** Speed. */",
                  '    float speed [-300..300] "mm/s";', "    /** Flag. */", "    bool fast;", "  }"]
    lines.append("}")
    return "\n".join(lines) + "\n"


def _condition(rng: random.Random, form: int) -> str:
    k = rng.randrange(3)
    j = rng.randrange(40)
    forms = [
        f"in.d{k}_{j} > {rng.randrange(-900, 900)} && in.b{k}_{(j + 1) % 40}",
        f"state_time > {rng.randrange(100, 5000)} || !in.b{k}_{j}",
        f"in.mode{k} == m{k}_{rng.randrange(6)}",
        f"fn{k}(x = in.d{k}_{j}, y = {rng.randrange(100)}) < limit{k}",
        f"(in.d{k}_{j} + in.d{k}_{(j + 3) % 40}) * 0.5 >= @speed",
        f"action_done && option_time > {rng.randrange(1000, 9000)}",
    ]
    return forms[form]


def _option(i: int, n: int, rng: random.Random) -> str:
    name = f"option_{i:03d}"
    children = [c for c in (2 * i + 1, 2 * i + 2) if c < n]
    states = [f"s{j}" for j in range(4 + i % 2)]
    lines = [f"/** Synthetic option {i}. */", f"option {name} {{", "  /** Speed to use. */",
             '  float @speed [0..400] "mm/s";', "  /** Hurry. */", "  bool @hurry;"]
    has_common = i % 4 == 0
    if has_common:
        lines += ["  common decision {", "    /** something urgent */",
                  f"    if (in.b0_{i % 40} && state_time > 10000)", "      goto s0;", "  }"]
    for j, state in enumerate(states):
        prefix = "initial " if j == 0 else ("target " if j == len(states) - 1 else "")
        lines.append(f"  {prefix}state {state} {{")
        lines.append("    decision {")
        lead = "else " if has_common else ""
        nxt = states[(j + 1) % len(states)]
        other = states[(j + 2) % len(states)]
        forms = rng.sample(range(6), 3)
        lines += [f"      {lead}if ({_condition(rng, forms[0])})", f"        goto {nxt};",
                  f"      else if ({_condition(rng, forms[1])})", f"        goto {other};",
                  f"      else if ({_condition(rng, forms[2])})", "        stay;", "      else",
                  "        stay;", "    }", "    action {"]
        k = rng.randrange(3)
        lines += [f"      out.d{k}_{rng.randrange(10)} = @hurry ? @speed * 2 : in.d{k}_{rng.randrange(40)} / 2;",
                  f"      out.mode{k} = in.b{k}_{rng.randrange(40)} ? m{k}_{rng.randrange(6)} : m{k}_{rng.randrange(6)};"]
        if children and j % 2 == 0:
            for c in children:
                lines.append(f"      option_{c:03d}(speed = @speed + {j}, hurry = in.b{k}_{rng.randrange(40)});")
        else:
            lines.append(f"      skill{rng.randrange(8)}(speed = -@speed, fast = !@hurry);")
        lines += ["    }", "  }"]
    lines.append("}")
    return "\n".join(lines) + "\n"


def generate(directory: Path, options: int = 120, seed: int = 1) -> Path:
    """Write the synthetic behavior into `directory`; returns its agents file."""
    rng = random.Random(seed)
    directory = Path(directory)
    (directory / "Symbols").mkdir(parents=True, exist_ok=True)
    (directory / "BasicBehaviors").mkdir(exist_ok=True)
    (directory / "Options").mkdir(exist_ok=True)
    includes = []
    for k in range(3):
        (directory / "Symbols" / f"synthetic_symbols_{k}.xabsl").write_text(_symbols(k))
        includes.append(f"Symbols/synthetic_symbols_{k}.xabsl")
    (directory / "BasicBehaviors" / "synthetic_behaviors.xabsl").write_text(_behaviors())
    includes.append("BasicBehaviors/synthetic_behaviors.xabsl")
    for i in range(options):
        (directory / "Options" / f"option_{i:03d}.xabsl").write_text(_option(i, options, rng))
        includes.append(f"Options/option_{i:03d}.xabsl")
    agents = ["/***", "Title: Synthetic", "*/"] + [f'include "{p}";' for p in includes]
    agents += ["/** The synthetic agent. */", 'agent synthetic("Synthetic", option_000);']
    root = directory / "agents.xabsl"
    root.write_text("\n".join(agents) + "\n")
    return root


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("directory", type=Path)
    parser.add_argument("--options", type=int, default=120)
    args = parser.parse_args()
    root = generate(args.directory, args.options)
    lines = sum(len(p.read_text().splitlines()) for p in args.directory.rglob("*.xabsl"))
    print(f"wrote {root} ({lines} lines)")


if __name__ == "__main__":
    main()
