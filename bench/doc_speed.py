"""Time to document the synthetic 120-option behavior with `xabsl doc` (budget: <= 5 s).

Generates the behavior of `bench/synthetic.py` into a temporary directory, compiles it, and
documents it several times into a fresh directory, timing the phases: compile, DOT building,
Graphviz rendering (batched, in `--jobs` parallel processes), page rendering and writing; then
the whole `xabsl doc` command, and `--check`. Prints figures; asserts nothing.

    python bench/doc_speed.py [--options 120] [--runs 3] [--jobs 2]
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--options", type=int, default=120)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()

    from synthetic import generate
    from xabsl.compiler import compile_project
    from xabsl.compiler import graphs as G
    import docs_gen
    from docs_gen import site as S
    from docs_gen.doc_command import register, run

    work = Path(tempfile.mkdtemp(prefix="doc-speed-"))
    agents = generate(work / "behavior", args.options)
    start = time.perf_counter()
    result = compile_project(agents)
    compile_s = time.perf_counter() - start
    model = result.model
    states = sum(len(o.states) for o in model.options.values())
    print(f"behavior: {len(model.options)} options, {states} states, {len(result.sources)} files; "
          f"compile {compile_s:.2f} s")

    # phases, measured separately
    start = time.perf_counter()
    sitemap = S.SiteMap(model)
    dots = []
    for option in model.options.values():
        links = S._graph_links(sitemap, sitemap.url(option), model)
        dots.append(G.option_graph_dot(model, option.name, links=links))
        dots += [G.decision_tree_dot(model, option.name, s.name, links=links) for s in option.states]
    dot_s = time.perf_counter() - start
    start = time.perf_counter()
    G.render_svgs(dots, inline=True, jobs=args.jobs)
    render_s = time.perf_counter() - start
    start = time.perf_counter()
    G.render_svgs(dots, inline=True, jobs=1)
    render_serial_s = time.perf_counter() - start
    print(f"graphs: {len(dots)} DOT graphs built in {dot_s:.2f} s; Graphviz {render_s:.2f} s "
          f"with {args.jobs} jobs ({render_serial_s:.2f} s with 1)")

    totals = []
    for i in range(args.runs):
        out = work / f"site{i}"
        start = time.perf_counter()
        files = docs_gen.generate_site(model, out, result.sources, jobs=args.jobs)
        totals.append(time.perf_counter() - start)
    size = sum(len(b) for b in files.values())
    pages = sum(1 for f in files if f.endswith(".html"))
    print(f"generate_site: {pages} pages, {size / 1e6:.1f} MB; "
          f"median {statistics.median(totals):.2f} s, best {min(totals):.2f} s over {args.runs} runs")

    cli = argparse.ArgumentParser(prog="xabsl")
    register(cli.add_subparsers(dest="command"))
    command = cli.parse_args(["doc", str(agents), "-o", str(work / "cli"), "--jobs", str(args.jobs)])
    start = time.perf_counter()
    with open(os.devnull, "w") as devnull:
        code = run(command, stderr=devnull)
    command_s = time.perf_counter() - start
    start = time.perf_counter()
    broken, checked = docs_gen.check_links(work / "cli")
    check_s = time.perf_counter() - start
    print(f"xabsl doc (compile + document): {command_s:.2f} s, exit {code} (budget 5 s)")
    print(f"--check: {checked} links, {len(broken)} broken, {check_s:.2f} s")


if __name__ == "__main__":
    main()
