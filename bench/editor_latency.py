"""Keystroke-to-updated-graph latency of the IDE for an option with 100 states.

Generates a behavior whose option `big` has 100 states (each with a described transition),
serves it with `xabsl edit` on a free 127.0.0.1 port, opens it in headless Debian chromium and
types one character at a time into a transition's description (which changes the edge label, so
every keystroke yields a new graph). For each keystroke it measures, in the page, the time from
the keydown event to the moment the graph shows the typed text (a label-only change is written
into the shown SVG at once) and to the moment its new layout is in the DOM; the same for bursts
of four keys 60 ms apart, from the last key. It also times the server's share
(analysis + DOT) in-process. Prints figures; asserts nothing (budget: median <= 150 ms).

    python bench/editor_latency.py [--states 100] [--keys 30] [--bursts 15]
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
from bench.ide_server import IdeServer  # noqa: E402

CHROMIUM_ARGS = ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--no-first-run", "--disable-sync"]

SYMBOLS = """/** Symbols of the latency benchmark. */
namespace bench_symbols("Benchmark Symbols") {
  /** A number that selects the next state. */
  float input bench.selector [0..100];
  /** What the current state asks for. */
  float output bench.request [0..100];
}
"""


def big_option(states: int) -> str:
    lines = ["/** An option with many states, for the latency benchmark. */", "option big {"]
    for i in range(states):
        nxt, skip = (i + 1) % states, (i + 7) % states
        prefix = "initial " if i == 0 else ("target " if i == states - 1 else "")
        lines += [
            f"  {prefix}state s{i} {{",
            "    decision {",
            f"      /** selector says {nxt} */",
            f"      if (bench.selector == {nxt})",
            f"        goto s{nxt};",
            f"      /** selector says {skip} */",
            f"      else if (bench.selector == {skip} && state_time > 100)",
            f"        goto s{skip};",
            "      else",
            "        stay;",
            "    }",
            "    action {",
            f"      bench.request = {i};",
            "    }",
            "  }",
        ]
    lines.append("}")
    return "\n".join(lines) + "\n"


def write_behavior(root: Path, states: int) -> Path:
    (root / "Symbols").mkdir(parents=True)
    (root / "Options").mkdir()
    (root / "Symbols" / "bench_symbols.xabsl").write_text(SYMBOLS)
    (root / "Options" / "big.xabsl").write_text(big_option(states))
    (root / "agents.xabsl").write_text(
        'include "Symbols/bench_symbols.xabsl";\ninclude "Options/big.xabsl";\n\n'
        '/** The benchmark agent. */\nagent bench("Benchmark", big);\n')
    return root


def debounce_ms() -> int:
    """The IDE's edit debounce, read from the front end so the figures stay honest. (An isolated
    keystroke, as typed here, is sent at once; the debounce applies within bursts of typing.)"""
    import re
    sender = (REPO / "editor" / "static" / "js" / "edit-sender.js").read_text()
    return int(re.search(r"EDIT_DEBOUNCE_MS = (\d+)", sender).group(1))


def server_share(root: Path, runs: int = 15) -> list[float]:
    """Milliseconds for one analysis of an edited buffer plus the option's DOT, in-process."""
    from xabsl.compiler.graphs import option_graph_dot
    from xabsl.compiler.workspace import Workspace

    path = (root / "Options" / "big.xabsl").resolve()
    text = path.read_text()
    workspace = Workspace(root / "agents.xabsl")
    workspace.analyze()
    times = []
    for i in range(runs):
        edited = text.replace("selector says 1 */", f"selector says 1 {'x' * (i + 1)} */", 1)
        start = time.perf_counter()
        workspace.set_buffer(path, edited)
        analysis = workspace.analyze()
        option_graph_dot(analysis.model, "big")
        times.append((time.perf_counter() - start) * 1000)
    return times


def browser_latency(root: Path, keys: int, bursts: int) -> dict:
    from playwright.sync_api import sync_playwright

    server = IdeServer(root, root.parent / "server.log")
    url = server.url
    try:
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(executable_path="/usr/bin/chromium", args=CHROMIUM_ARGS)
            page = browser.new_page(viewport={"width": 1400, "height": 900})
            page.goto(url)
            page.wait_for_selector("body[data-ready=true]")
            page.click('li.file[data-path="Options/big.xabsl"]')
            page.wait_for_selector('#option-graph g.node[id="state_s99"]', timeout=60000)
            # The graph counts as updated when its SVG shows the label text typed so far.
            page.evaluate("""() => {
                window.__bench = {keydown: 0, expect: null, results: []};
                document.addEventListener('keydown', () => { window.__bench.keydown = performance.now(); }, true);
                const graph = document.getElementById('option-graph');
                new MutationObserver((mutations) => {
                    const b = window.__bench;
                    // (long labels are wrapped into lines by the graph builder: compare without spaces)
                    if (!b.expect || !graph.textContent.replace(/\s+/g, '').includes(b.expect.replace(/\s+/g, ''))) return;
                    const marks = {};
                    for (const m of performance.getEntriesByType('mark')) if (m.startTime >= b.keydown) marks[m.name] ??= m.startTime - b.keydown;
                    const laidOut = mutations.some(m => m.type === 'childList' && m.target === graph);
                    b.results.push([performance.now() - b.keydown, window.xabslIde.optionGraph.lastRenderMs, marks,
                                    laidOut ? performance.now() - b.keydown : null, window.xabslIde.optionGraph.renders]);
                    b.expect = null;
                }).observe(graph, {childList: true, subtree: true, characterData: true});
            }""")
            text = page.evaluate("() => window.xabslIde.pane.view.state.doc.toString()")
            offset = text.index("selector says 1 */") + len("selector says 1")
            page.evaluate("o => { const v = window.xabslIde.pane.view; v.focus(); v.dispatch({selection: {anchor: o}}); }", offset)
            time.sleep(0.5)
            label = "selector says 1"

            def measure(keys_typed: str, delay_ms: float) -> None:
                nonlocal label
                label += keys_typed
                before = page.evaluate("e => { window.__bench.expect = e; return window.__bench.results.length; }", label)
                page.keyboard.type(keys_typed, delay=delay_ms)
                page.wait_for_function("n => window.__bench.results.length > n", arg=before, timeout=10000)
                # ... and, when the text was written into the shown graph, until its new layout is in
                page.wait_for_function("""() => { const b = window.__bench, r = b.results[b.results.length - 1];
                    if (r[3] === null && window.xabslIde.optionGraph.renders > r[4]) {
                        const shown = performance.getEntriesByName('xabsl:graph-shown');
                        r[3] = shown[shown.length - 1].startTime - b.keydown;
                    }
                    return r[3] !== null; }""", timeout=10000)
                time.sleep(0.3)

            for _ in range(keys + 2):  # isolated keystrokes; the first two warm up
                measure("x", 0)
            isolated = page.evaluate("() => window.__bench.results")[2:]
            for _ in range(bursts):  # bursts: 4 keys 60 ms apart, timed from the last one
                measure("abcd", 60)
            burst = page.evaluate("() => window.__bench.results")[keys + 2:]
            nodes = page.locator("#option-graph g.node").count()
            browser.close()
    finally:
        server.stop()
    stages: dict[str, list[float]] = {}
    for r in isolated:
        for name, at in r[2].items():
            stages.setdefault(name, []).append(at)
    return {"total": [r[0] for r in isolated], "render": [r[1] for r in isolated], "nodes": nodes,
            "stages": stages, "burst": [r[0] for r in burst], "laid_out": [r[3] for r in isolated],
            "burst_laid_out": [r[3] for r in burst]}


def describe(values: list[float]) -> str:
    ordered = sorted(values)
    p90 = ordered[min(len(ordered) - 1, int(round(0.9 * (len(ordered) - 1))))]
    return (f"median {statistics.median(values):6.1f} ms   p90 {p90:6.1f} ms   "
            f"min {ordered[0]:6.1f} ms   max {ordered[-1]:6.1f} ms   (n={len(values)})")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--states", type=int, default=100)
    parser.add_argument("--keys", type=int, default=30)
    parser.add_argument("--bursts", type=int, default=15)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        root = write_behavior(Path(tmp) / "bench_behavior", args.states)
        server = server_share(root)
        browser = browser_latency(root, args.keys, args.bursts)
    EDIT_DEBOUNCE_MS = debounce_ms()
    print(f"option with {args.states} states ({browser['nodes']} graph nodes), {args.keys} keystrokes")
    print(f"keystroke -> graph shows the text (isolated keystrokes): {describe(browser['total'])}")
    print(f"keystroke -> graph laid out again (isolated keystrokes): {describe(browser['laid_out'])}")
    print(f"  of which Graphviz (viz.js) layout + SVG:           {describe(browser['render'])}")
    print(f"server share (analysis of the edited buffer + DOT):   {describe(server)}")
    print("stages, time after the keydown (median):")
    for name, values in sorted(browser["stages"].items(), key=lambda kv: statistics.median(kv[1])):
        print(f"  {name:28s} {statistics.median(values):6.1f} ms")
    burst = browser["burst"]
    print(f"last keystroke of a 4-key burst -> graph shows the text (incl. {EDIT_DEBOUNCE_MS} ms debounce): {describe(burst)}")
    print(f"last keystroke of a 4-key burst -> graph laid out again: {describe(browser['burst_laid_out'])}")
    print(f"target: median <= 150 ms -> {'met' if statistics.median(browser['total']) <= 150 else 'NOT met'} "
          f"(isolated keystroke), {'met' if statistics.median(burst) <= 150 else 'NOT met'} (end of a burst)")
    print(f"machine load average while measuring: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    return 0


if __name__ == "__main__":
    sys.exit(main())
