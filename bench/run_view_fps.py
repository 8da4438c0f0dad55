"""The run view's drawing rate in real Chromium and its bandwidth on the simulation channel.

Serves the bundled soccer behavior with `xabsl edit` on a free 127.0.0.1 port, opens the IDE in
headless Debian chromium, opens the Simulation panel, puts the 4 v 4 game (soccer against the
ball chaser) into PLAYING and plays it at each speed for a while, then saves the game as a log
and replays that at 1x (the design's P4: log playback). The page counts its animation
frames (the field is drawn on each one) and the bytes the simulation channel received; the
benchmark reads both at the start and the end of each period. At 10x and "max" it also times
how long a pause takes from the click to the paused frame (responsiveness). Prints figures;
asserts nothing (bars: >= 55 fps at 1x, <= 200 kB/s at 1x).

    python bench/run_view_fps.py [--seconds 10] [--speeds 1,10,0]
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
from bench.ide_server import IdeServer, copy_example  # noqa: E402

CHROMIUM_ARGS = ["--headless=new", "--no-sandbox", "--disable-background-networking",
                 "--disable-component-update", "--no-first-run", "--disable-sync"]


def measure(page, seconds: float) -> dict:
    start = page.evaluate("() => ({draws: xabslRun.field.draws, bytes: xabslRun.channel.received,"
                          " frame: xabslRun.frame.frame, t: performance.now()})")
    # The longest gap between two animation frames, measured in the page.
    page.evaluate("""() => { window.benchGap = 0; let last = performance.now();
        const tick = (now) => { window.benchGap = Math.max(window.benchGap, now - last); last = now;
                                if (window.benchRun) requestAnimationFrame(tick); };
        window.benchRun = true; requestAnimationFrame(tick); }""")
    time.sleep(seconds)
    end = page.evaluate("() => { window.benchRun = false; return {draws: xabslRun.field.draws,"
                        " bytes: xabslRun.channel.received, frame: xabslRun.frame.frame, t: performance.now(),"
                        " gap: window.benchGap}; }")
    wall = (end["t"] - start["t"]) / 1000
    return {"fps": (end["draws"] - start["draws"]) / wall, "kBps": (end["bytes"] - start["bytes"]) / wall / 1000,
            "sim_x": (end["frame"] - start["frame"]) * 0.032 / wall, "gap_ms": end["gap"]}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="wall seconds per speed (default 10)")
    parser.add_argument("--speeds", default="1,10,0", help="speeds to measure, 0 = as fast as possible")
    args = parser.parse_args()
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as tmp:
        root = copy_example(Path(tmp) / "soccer")
        server = IdeServer(root, Path(tmp) / "server.log", start_timeout=30)
        url = server.url
        try:
            with sync_playwright() as playwright:
                browser = playwright.chromium.launch(executable_path="/usr/bin/chromium", args=CHROMIUM_ARGS)
                page = browser.new_page(viewport={"width": 1600, "height": 1000})
                page.goto(url)
                page.wait_for_selector("body[data-ready=true]", timeout=30000)
                page.click("button[data-panel=simulation]")
                page.wait_for_function("() => window.xabslRun && window.xabslRun.frame", timeout=30000)
                page.click("[data-testid=sim-gc-playing]")
                # every robot's tree and two watches, as when someone inspects a game
                page.evaluate("() => xabslRun.selectRobot(1)")
                load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
                print(f"4 v 4, soccer vs ball chaser, {args.seconds:g} s per speed, viewport 1600x1000; "
                      f"{os.cpu_count()} cores, load average {load}")
                print(f"{'speed':>6} {'fps':>7} {'max gap':>8} {'kB/s':>8} {'sim x':>7} {'pause':>8}")
                for speed in (float(s) for s in args.speeds.split(",")):
                    page.select_option("[data-testid=sim-speed]", f"{speed:g}")
                    page.click("[data-testid=sim-play]")
                    page.wait_for_function("() => xabslRun.frame.playing")
                    time.sleep(0.5)
                    m = measure(page, args.seconds)
                    t0 = time.perf_counter()
                    page.click("[data-testid=sim-play]")
                    page.wait_for_function("() => !xabslRun.frame.playing")
                    pause_ms = (time.perf_counter() - t0) * 1000
                    label = "max" if speed == 0 else f"{speed:g}x"
                    print(f"{label:>6} {m['fps']:7.1f} {m['gap_ms']:6.0f}ms {m['kBps']:8.1f} {m['sim_x']:7.1f} "
                          f"{pause_ms:6.0f}ms")
                # the same game saved as a log and replayed at 1x (simulation design P4)
                page.fill("[data-testid=sim-log-path]", "runs/bench.jsonl")
                page.click("[data-testid=sim-save-log]")
                page.wait_for_function("() => document.querySelector('.run-message').textContent.startsWith('saved')",
                                       timeout=120000)
                page.click("[data-testid=sim-open-log]")
                page.wait_for_function("() => xabslRun.table.log && xabslRun.frame", timeout=120000)
                page.select_option("[data-testid=sim-speed]", "1")
                page.click("[data-testid=sim-play]")
                page.wait_for_function("() => xabslRun.frame.playing")
                m = measure(page, min(args.seconds, 5.0))
                print(f"{'log 1x':>6} {m['fps']:7.1f} {m['gap_ms']:6.0f}ms {m['kBps']:8.1f} {m['sim_x']:7.1f}")
                browser.close()
        finally:
            server.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
