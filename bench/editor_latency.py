"""Keystroke-to-updated-graph latency of the IDE for an option with 100 states.

Generates a behavior whose option `big` has 100 states (each with a described transition, 1,503
lines), serves it with `xabsl edit` on a free 127.0.0.1 port, opens it in headless Debian chromium
and types into a transition's description (which changes an edge label, so every keystroke yields
a new graph): isolated keystrokes, and bursts of four keys 60 ms apart timed from the last key.
For each measured key it reports the time from the keydown until the graph shows the typed text
(a label-only change is written into the shown SVG at once) and until the graph's new layout is
in the DOM, and splits the latter into stages with probes the benchmark installs in the page
(nothing in the IDE is changed for it):

    input     keydown -> the edited buffer goes out on the websocket
    server    sent -> the graph message of that version arrives (analysis, DOT, transport,
              and waiting for an analysis of an earlier key still running)
    handle    graph message -> its DOT goes to the layout worker (main thread)
    layout    the worker's Graphviz (viz.js) layout + SVG, and the hand-over both ways
    insert    layout result -> the SVG is in the DOM

It also times the server's share (analysis + graph message) in-process, stably, over many
repetitions, and the parse of the edited file in it (the edited state re-parsed alone, against
the whole file). Prints figures; asserts nothing (budget: median <= 150 ms).

    python bench/editor_latency.py [--states 100] [--keys 20] [--bursts 20]
"""
from __future__ import annotations

import argparse
import json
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
STAGES = ("input", "server", "handle", "layout", "insert")

SYMBOLS = """/** Symbols of the latency benchmark. */
namespace bench_symbols("Benchmark Symbols") {
  /** A number that selects the next state. */
  float input bench.selector [0..100];
  /** What the current state asks for. */
  float output bench.request [0..100];
}
"""

# Probes installed before the IDE's scripts run: the times (performance.now) of keydowns, of
# buffers sent (with their version), of graph messages received (with theirs), of DOTs posted to
# the layout worker and its answers, and of new SVGs in the option graph.
PROBES = r"""
(() => {
  const log = window.__latency = {keys: [], sent: [], graphs: [], posts: [], replies: [], svgs: [], expect: null, shown: []};
  document.addEventListener('keydown', () => log.keys.push(performance.now()), true);
  const send = WebSocket.prototype.send;
  WebSocket.prototype.send = function (data) {
    const m = typeof data === 'string' && /^\{"type":"change".*"version":(\d+)\}$/s.exec(data);
    if (m) log.sent.push([performance.now(), +m[1]]);
    return send.call(this, data);
  };
  // `seen(event)` before every message handler assigned to `onmessage` of `proto`'s objects.
  const onMessages = (proto, seen) => {
    const onmessage = Object.getOwnPropertyDescriptor(proto, 'onmessage');
    Object.defineProperty(proto, 'onmessage', {
      get() { return onmessage.get.call(this); },
      set(handler) { onmessage.set.call(this, (event) => { seen(event); return handler(event); }); },
    });
  };
  onMessages(WebSocket.prototype, (event) => {
    const m = /^\{"type": "graph", "path": "[^"]*", "version": (\d+)/.exec(event.data.slice(0, 400));
    if (m) log.graphs.push([performance.now(), +m[1]]);
  });
  const post = Worker.prototype.postMessage;
  Worker.prototype.postMessage = function (message) {
    if (message && message.dot) log.posts.push([performance.now(), message.seq]);
    return post.call(this, message);
  };
  onMessages(Worker.prototype, (event) => log.replies.push([performance.now(), event.data.seq, event.data.ms ?? null]));
  const watch = () => {
    const graph = document.getElementById('option-graph');
    if (!graph) return void requestAnimationFrame(watch);
    new MutationObserver((mutations) => {
      const now = performance.now();
      if (mutations.some((m) => m.type === 'childList' && m.target === graph)) log.svgs.push(now);
      // long labels are wrapped into lines by the graph builder: compare without spaces
      if (log.expect && graph.textContent.replace(/\s+/g, '').includes(log.expect)) {
        log.shown.push(now);
        log.expect = null;
      }
    }).observe(graph, {childList: true, subtree: true, characterData: true});
  };
  document.addEventListener('DOMContentLoaded', watch);
})();
"""

# The record of the key typed last, once its graph has its new layout (null until then).
RECORD = r"""
(version) => {
  const log = window.__latency, key = log.keys[log.keys.length - 1];
  const after = (list, t) => list.find((e) => (Array.isArray(e) ? e[0] : e) >= t);
  const sent = log.sent.find((s) => s[1] >= version);
  const graph = log.graphs.find((g) => g[1] >= version);
  if (!sent || !graph) return null;
  const post = after(log.posts, graph[0]);
  const reply = post && log.replies.find((r) => r[1] === post[1]);
  const svg = reply && after(log.svgs, reply[0]);
  const shown = after(log.shown, key);
  if (svg === undefined || shown === undefined) return null;
  return {shown: shown - key, laid_out: svg - key, worker_ms: reply[2],
          stages: {input: sent[0] - key, server: graph[0] - sent[0], handle: post[0] - graph[0],
                   layout: reply[0] - post[0], insert: svg - reply[0]}};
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


def parse_share(states: int, runs: int = 20) -> dict[str, list[float]]:
    """Milliseconds to parse the big option after a keystroke in a label of its first state (the
    benchmark's edit: every later state's spans move), of its middle one, and the whole file."""
    from xabsl.parser.incremental import reparse_state
    from xabsl.parser.parse import parse
    from xabsl.source import SourceFile

    path = Path("big.xabsl")
    text = big_option(states)
    old = SourceFile(path, text)
    tree, _ = parse(old)
    middle = states // 2
    labels = {"state s0 (the first)": "selector says 1 */", f"state s{middle}": f"selector says {middle + 1} */"}
    times: dict[str, list[float]] = {name: [] for name in [*labels, "whole file"]}
    for i in range(runs):
        for name, label in labels.items():
            new = SourceFile(path, text.replace(label, f"{label[:-3]}{'x' * (i + 1)} */", 1))
            start = time.perf_counter()
            if reparse_state(old, tree, new) is None:
                raise SystemExit(f"the edit of {name} was not re-parsed as one state")
            times[name].append((time.perf_counter() - start) * 1000)
        start = time.perf_counter()
        parse(new)
        times["whole file"].append((time.perf_counter() - start) * 1000)
    return times


def server_share(root: Path, runs: int = 40) -> dict[str, list[float]]:
    """Milliseconds per edit of the server's work, in-process: the analysis of the edited buffer,
    and the graph message (DOT, state table, node map) encoded as the websocket sends it."""
    from editor.server.analysis import AnalysisSession
    from editor.server.project import Project

    session = AnalysisSession(Project.open(root))
    session.view = "option"
    path = (root / "Options" / "big.xabsl").resolve()
    text = path.read_text()
    times: dict[str, list[float]] = {"analysis": [], "graph message": []}
    for i in range(runs + 2):  # the first two warm up
        edited = text.replace("selector says 1 */", f"selector says 1 {'x' * (i + 1)} */", 1)
        start = time.perf_counter()
        session.set_buffer(path, edited, i + 1)
        session.ensure_analyzed()
        analysed = time.perf_counter()
        json.dumps(session.graph_message(path))
        done = time.perf_counter()
        if i >= 2:
            times["analysis"].append((analysed - start) * 1000)
            times["graph message"].append((done - analysed) * 1000)
    return times


class LatencyPage:
    """The big option open in the IDE at `url`, with the probes in, the cursor in a label."""

    def __init__(self, browser, url: str):
        self.page = browser.new_page(viewport={"width": 1400, "height": 900})
        self.page.add_init_script(PROBES)
        self.page.goto(url)
        self.page.wait_for_selector("body[data-ready=true]")
        self.page.click('li.file[data-path="Options/big.xabsl"]')
        self.page.wait_for_selector('#option-graph g.node[id="state_s99"]', timeout=60000)
        text = self.page.evaluate("() => window.xabslIde.pane.view.state.doc.toString()")
        self.label = "selector says 1"
        offset = text.index(self.label + " */") + len(self.label)
        self.page.evaluate("o => { const v = window.xabslIde.pane.view; v.focus(); v.dispatch({selection: {anchor: o}}); }", offset)
        time.sleep(0.5)

    def type(self, keys: str, delay_ms: float) -> dict:
        """Type `keys` (`delay_ms` apart) and wait for the graph's new layout; the last key's record."""
        self.label += keys
        self.page.evaluate("e => { window.__latency.expect = e; }", self.label.replace(" ", ""))
        self.page.keyboard.type(keys, delay=delay_ms)
        # the version once the editor has taken in the last key (it may do so after the key event)
        version = self.page.wait_for_function(
            "t => window.xabslIde.pane.view.state.doc.toString().includes(t) && "
            "window.xabslIde.store.getState().tabs.find((tab) => tab.path === window.xabslIde.pane.path).version",
            arg=self.label + " */", timeout=10000).json_value()
        handle = self.page.wait_for_function(RECORD, arg=version, timeout=10000, polling=50)
        record = handle.json_value()
        time.sleep(0.3)  # let the page settle before the next key
        return record

    def close(self) -> None:
        self.page.close()


def measure(url: str, keys: int, bursts: int, *, chromium: str = "/usr/bin/chromium") -> dict[str, list[dict]]:
    """Records of `keys` isolated keystrokes and of the last keys of `bursts` bursts."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
        try:
            page = LatencyPage(browser, url)
            page.type("x", 0)  # warm up
            page.type("x", 0)
            isolated = [page.type("x", 0) for _ in range(keys)]
            burst = [page.type("abcd", 60) for _ in range(bursts)]
            page.close()
        finally:
            browser.close()
    return {"isolated": isolated, "burst": burst}


def describe(values: list[float]) -> str:
    ordered = sorted(values)
    p90 = ordered[min(len(ordered) - 1, int(round(0.9 * (len(ordered) - 1))))]
    return (f"median {statistics.median(values):6.1f} ms   p90 {p90:6.1f} ms   "
            f"min {ordered[0]:6.1f} ms   max {ordered[-1]:6.1f} ms   (n={len(values)})")


def report(name: str, records: list[dict]) -> None:
    print(f"{name}:")
    print(f"  keydown -> graph shows the text:  {describe([r['shown'] for r in records])}")
    print(f"  keydown -> graph laid out again:  {describe([r['laid_out'] for r in records])}")
    for stage in STAGES:
        print(f"    {stage:8s}                        {describe([r['stages'][stage] for r in records])}")
    print(f"    (Graphviz in the worker:        {describe([r['worker_ms'] for r in records])})")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--states", type=int, default=100)
    parser.add_argument("--keys", type=int, default=20)
    parser.add_argument("--bursts", type=int, default=20)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        root = write_behavior(Path(tmp) / "bench_behavior", args.states)
        share = server_share(root)
        parses = parse_share(args.states)
        server = IdeServer(root, Path(tmp) / "server.log")
        try:
            records = measure(server.url, args.keys, args.bursts)
        finally:
            server.stop()
    lines = len(big_option(args.states).splitlines())
    print(f"option with {args.states} states ({lines} lines); each key changes an edge label")
    report("isolated keystrokes", records["isolated"])
    report("last key of a burst of 4 keys 60 ms apart", records["burst"])
    print("server share in-process, per edit:")
    for name, values in share.items():
        print(f"  {name:14s} {describe(values)}")
    print("  the parse of the edited file in it, re-parsing the edited state alone, or whole:")
    for name, values in parses.items():
        print(f"    {name:20s} {describe(values)}")
    laid_out = statistics.median(r["laid_out"] for r in records["burst"])
    print(f"target: last key of a burst -> new layout, median <= 150 ms: {laid_out:.1f} ms, "
          f"{'met' if laid_out <= 150 else 'NOT met'}")
    print(f"machine load average while measuring: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    return 0


if __name__ == "__main__":
    sys.exit(main())
