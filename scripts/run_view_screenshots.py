"""Screenshots of the IDE's run view for the README (run by scripts/screenshots).

A scratch copy of examples/behaviors/soccer is served by `xabsl edit` on a free loopback port and
driven in the Debian chromium: a game is put into PLAYING and run for a few seconds, a robot is
selected (its activation tree, its team, watches), and the option it is in is opened, so its
graph shows the active state; a second picture shows why a decision fired, on the decision-tree
graph and inline in the editor, with coverage on. The images are written atomically.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
from bench.ide_server import IdeServer, copy_example  # noqa: E402
from xabsl.atomic import write_atomic  # noqa: E402

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--headless=new", "--no-sandbox", "--disable-background-networking", "--no-first-run", "--disable-sync"]


def robot_point(page, robot: int) -> tuple[float, float]:
    return tuple(page.evaluate("""(r) => { const f = xabslRun.frame.robots[r], c = xabslRun.field._scale();
        return [c.rect.left + c.cx + f[0] * c.s, c.rect.top + c.cy - f[1] * c.s]; }""", robot))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", type=Path, default=REPO / "docs" / "images", help="where the images go")
    args = parser.parse_args()
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as tmp:
        root = copy_example(Path(tmp) / "soccer")
        # a plain environment, so nothing of the caller's shell changes the pictures
        server = IdeServer(root, Path(tmp) / "server.log", start_timeout=30, environment={"PATH": "/usr/bin:/bin"})
        url = server.url
        try:
            with sync_playwright() as playwright:
                browser = playwright.chromium.launch(executable_path=CHROMIUM, args=ARGS)
                page = browser.new_page(viewport={"width": 1600, "height": 1000})
                page.goto(url)
                page.wait_for_selector("body[data-ready=true]")
                page.click("button[data-panel=simulation]")
                page.wait_for_function("() => window.xabslRun && window.xabslRun.frame")
                page.click("[data-testid=sim-gc-playing]")
                page.select_option("[data-testid=sim-speed]", "0")
                page.click("[data-testid=sim-play]")
                page.wait_for_function("() => xabslRun.frame.t_ms > 9000", timeout=60000)
                page.click("[data-testid=sim-play]")
                page.wait_for_function("() => !xabslRun.frame.playing")
                page.mouse.click(*robot_point(page, 1))
                page.wait_for_function("() => xabslRun.robot === 1")
                for symbol in ("ball.distance", "ball.angle", "motion.type"):
                    page.fill("[data-testid=sim-watch-add]", symbol)
                    page.press("[data-testid=sim-watch-add]", "Enter")
                page.select_option("[data-testid=sim-speed]", "1")
                page.click("[data-testid=sim-play]")
                page.wait_for_timeout(3000)
                page.click("[data-testid=sim-play]")
                page.wait_for_function("() => !xabslRun.frame.playing")
                page.click("[data-testid=activation-tree] .tree-node[data-name=play_soccer]")
                page.wait_for_selector("#option-graph g.node.sim-active")
                page.wait_for_timeout(500)
                write_atomic(args.out / "run-view.png", page.screenshot())
                # why, on the decision tree and in the editor, with coverage
                page.click("[data-testid=activation-tree] .tree-node[data-name=handle_game_state]")
                page.wait_for_selector("#tabs .tab.active[data-path='Options/handle_game_state.xabsl']")
                page.click("[data-testid=sim-step]")
                page.wait_for_selector(".cm-line[data-why]")
                # the cursor into the state the decision ran in: the Decision view shows its tree
                page.evaluate("""() => { const why = xabslRun.frame.detail['1'].why, v = xabslIde.pane.view;
                    const line = v.state.doc.line(xabslRun._teamTable().sources[why.option].states[why.state]);
                    v.focus(); v.dispatch({selection: {anchor: line.from + line.length - 2}, scrollIntoView: true}); }""")
                page.click(".graph-toolbar button[data-view=decision]")
                page.wait_for_selector("#decision-graph g.node.sim-why-leaf", state="attached")
                page.click("[data-testid=sim-coverage]")
                page.wait_for_selector("[data-testid=sim-never] .coverage-never")
                page.wait_for_timeout(500)
                write_atomic(args.out / "run-view-why.png", page.screenshot())
                browser.close()
        finally:
            server.stop()
    print("wrote run-view.png and run-view-why.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
