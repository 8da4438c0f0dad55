"""The "Show option graph" webview in real Chromium: its page (media/graph-view.html filled as the
extension fills it), its script and viz.js from the lockfile, fed with the answer of the real
language server to `xabsl/optionGraph`. Only the webview host's message channel is provided by
the test (VS Code's `acquireVsCodeApi`)."""
from __future__ import annotations

import functools
import http.server
import shutil
import threading

import pytest

from fixture_paths import TINY_SOCCER
from vscode_paths import EXTENSION
from lsp_client import LspClient, position_of

pytestmark = pytest.mark.browser

HOST_API = """
window.__posted = [];
window.acquireVsCodeApi = () => ({ postMessage: (m) => window.__posted.push(m), getState: () => null, setState: () => {} });
"""


@pytest.fixture
def webview_url(tmp_path):
    """The template filled with loopback URLs, served with the extension's files."""
    if not (EXTENSION / "node_modules" / "@viz-js" / "viz" / "dist" / "viz.js").exists():
        pytest.fail("viz.js is missing: run scripts/setup (npm ci in editors/vscode)")
    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=str(EXTENSION))
    handler.log_message = lambda *args: None
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    base = f"http://127.0.0.1:{httpd.server_address[1]}"
    html = (EXTENSION / "media" / "graph-view.html").read_text()
    values = {"csp": f"default-src 'none'; style-src {base}; script-src {base} 'wasm-unsafe-eval';",
              "style": f"{base}/media/graph-view.css", "script": f"{base}/media/graph-view.js",
              "viz": f"{base}/node_modules/@viz-js/viz/dist/viz.js"}
    for key, value in values.items():
        html = html.replace("{{" + key + "}}", value)
    (EXTENSION / "build").mkdir(exist_ok=True)
    page_file = EXTENSION / "build" / f"webview-test-{tmp_path.name}.html"
    page_file.write_text(html)
    yield f"{base}/build/{page_file.name}"
    httpd.shutdown()
    page_file.unlink()


def test_graph_follows_the_server_and_reports_clicks(chromium, webview_url, tmp_path):
    behavior = tmp_path / "tiny_soccer"
    shutil.copytree(TINY_SOCCER, behavior, ignore=shutil.ignore_patterns("expected"))
    path = behavior / "Options/go_to_ball.xabsl"
    text = path.read_text()
    client = LspClient()
    context = chromium.new_context()
    try:
        client.initialize(behavior)
        uri = client.open(path)
        client.diagnostics(uri, 1)
        graph = client.request("xabsl/optionGraph", {"uri": uri, "position": position_of(text, "goto arrived")})
        assert graph["ok"]

        page = context.new_page()
        errors = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.add_init_script(HOST_API)
        page.goto(webview_url)
        page.evaluate("graph => window.postMessage({type: 'graph', graph}, '*')", graph)
        page.wait_for_selector("#graph svg g.node.state", timeout=15000)
        titles = page.eval_on_selector_all("#graph g.node.state title", "ts => ts.map(t => t.textContent)")
        assert titles == ["state_search", "state_approach", "state_arrived"]
        assert page.get_attribute("#graph g.node.current", "id") == "state_approach"
        assert page.get_attribute("body", "data-option") == "go_to_ball"

        page.click("#graph g#state_arrived")
        [posted] = page.evaluate("window.__posted")
        arrived = next(s for s in graph["states"] if s["name"] == "arrived")
        assert posted == {"type": "reveal", "uri": uri, "range": arrived["range"]}

        # an error in the option: the banner says so and the last good graph stays, dimmed
        # (not replaced by the recovered one)
        client.change(uri, 2, text.replace("goto arrived;", "goto nowhere;\n  }\n  state extra {\n    action {\n    }"))
        client.diagnostics(uri, 2)
        broken = client.request("xabsl/optionGraph", {"uri": uri, "position": {"line": 0, "character": 0}})
        assert broken["recovered"] and "state_extra" in broken["dot"]
        page.evaluate("graph => window.postMessage({type: 'graph', graph}, '*')", broken)
        page.wait_for_selector("#graph.stale svg", timeout=5000)
        assert "error" in page.text_content("#banner") and page.is_visible("#banner")
        assert page.query_selector("#graph g#state_extra") is None

        # the expand switch asks the extension for the other drawing
        page.check("#expand-common")
        assert page.evaluate("window.__posted")[-1] == {"type": "expandCommon", "value": True}
        assert not errors, errors
    finally:
        context.close()
        assert client.close() == 0


def test_a_view_without_a_good_graph_draws_the_recovered_one(chromium, webview_url, tmp_path):
    behavior = tmp_path / "tiny_soccer"
    shutil.copytree(TINY_SOCCER, behavior, ignore=shutil.ignore_patterns("expected"))
    path = behavior / "Options/go_to_ball.xabsl"
    client = LspClient()
    context = chromium.new_context()
    try:
        client.initialize(behavior)
        uri = client.open(path, path.read_text().replace("goto arrived;", "goto nowhere;"))
        client.diagnostics(uri, 1)
        graph = client.request("xabsl/optionGraph", {"uri": uri})
        assert graph["ok"] is False and graph["recovered"]
        page = context.new_page()
        page.add_init_script(HOST_API)
        page.goto(webview_url)
        page.evaluate("graph => window.postMessage({type: 'graph', graph}, '*')", graph)
        page.wait_for_selector("#graph svg g#state_arrived", timeout=15000)
        assert "(the graph of what could be read)" in page.text_content("#banner")
        assert page.query_selector("#graph.stale") is None
    finally:
        context.close()
        assert client.close() == 0
