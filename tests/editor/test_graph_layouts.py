"""Which graphs the graph pane lays out, in Debian chromium: only those of the newest text sent, and
never a layout that the text shown has overtaken; label changes show at once either way."""
from __future__ import annotations

import pytest

from test_e2e import OPTION_FILE, editor_text, open_file, set_cursor, wait_for_graph

pytestmark = pytest.mark.browser

EDGE = "transition_arrived__approach"
LABEL_TEXT = f"() => document.querySelector('#option-graph g.edge[id=\"{EDGE}\"]').textContent"

# Graph messages are held back while window.__hold is set (as when the analysis of a key is still
# on its way while the next key is sent), and delivered by window.__release(); window.__layouts
# counts the DOTs sent to the layout workers.
HOLD_GRAPHS = r"""
(() => {
  window.__layouts = 0;
  const post = Worker.prototype.postMessage;
  Worker.prototype.postMessage = function (message) {
    if (message && message.dot) window.__layouts++;
    return post.call(this, message);
  };
  window.__held = [];  // [handler, event]: each socket's own (the run view has a socket too)
  window.__hold = false;
  window.__release = () => { for (const [handler, event] of window.__held.splice(0)) handler(event); };
  const onmessage = Object.getOwnPropertyDescriptor(WebSocket.prototype, 'onmessage');
  Object.defineProperty(WebSocket.prototype, 'onmessage', {
    get() { return onmessage.get.call(this); },
    set(handler) {
      onmessage.set.call(this, (event) => {
        if (window.__hold && event.data.startsWith('{"type": "graph"')) window.__held.push([handler, event]);
        else handler(event);
      });
    },
  });
})();
"""


@pytest.fixture
def holding_page(chromium, ide):
    context = chromium.new_context(viewport={"width": 1400, "height": 900})
    context.add_init_script(HOLD_GRAPHS)
    page = context.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(ide.url)
    page.wait_for_selector("body[data-ready=true]", timeout=15000)
    yield page
    context.close()
    assert not errors, errors


# The version of the edited tab once the editor has taken in all keys typed (it may apply the last
# one after the key event was dispatched).
NEWEST_VERSION = """t => window.xabslIde.pane.view.state.doc.toString().includes(t)
    && window.xabslIde.store.getState().tabs.find(tab => tab.path === window.xabslIde.pane.path).version"""


def renders(page) -> int:
    return page.evaluate("() => window.xabslIde.optionGraph.renders")


def test_a_graph_overtaken_by_newer_text_shows_its_labels_but_is_not_laid_out(holding_page):
    page = holding_page
    open_file(page, OPTION_FILE)
    text = editor_text(page)
    wait_for_graph(page, "arrived")
    set_cursor(page, text.index("/** the ball moved away") + len("/** the ball moved away"))
    before = renders(page)
    page.evaluate("() => { window.__hold = true; window.__layouts = 0; }")
    page.keyboard.type(" far")                                   # its graph is held back ...
    page.wait_for_function("() => window.__held.length > 0", timeout=10000)
    page.keyboard.type("ther")                                   # ... while the next text goes out
    version = page.wait_for_function(NEWEST_VERSION, arg="away farther", timeout=10000).json_value()
    page.evaluate("() => { window.__hold = false; window.__release(); }")
    # the older graphs patch the shown labels; only the newest one is laid out
    page.wait_for_function("v => window.xabslIde.store.getState().graph.version === v", arg=version, timeout=10000)
    page.wait_for_function(f"() => {LABEL_TEXT}().includes('away farther')", timeout=10000)
    page.wait_for_function("n => window.xabslIde.optionGraph.renders > n", arg=before, timeout=10000)
    page.wait_for_timeout(500)
    assert page.evaluate("() => window.__layouts") == 1
    assert renders(page) == before + 1
    assert not page.evaluate("() => window.xabslIde.store.getState().graph.superseded")
    assert "away farther" in page.evaluate(LABEL_TEXT)


# The graph pane's module on its own, with two DOTs that differ in one edge label.
GRAPH_VIEW = r"""
async () => {
  const { GraphView } = await import('/js/graph-view.js');
  const box = document.createElement('div'), banner = document.createElement('div');
  document.body.append(box, banner);
  const view = new GraphView(box, banner, { onNode() {} });
  const dot = (label) => `digraph g {\n  "a" [id="a"];\n  "b" [id="b"];\n  "a" -> "b" [id="ab", label="${label}"];\n}`;
  const shown = () => [view.renders, box.querySelector('g[id="ab"] text').textContent];
  const steps = {};
  await view.show(dot('one'));
  steps.first = shown();
  await view.show(dot('two'), { superseded: true });
  steps.superseded = shown();
  await view.show(dot('one'));           // the shown layout's own text again
  steps.back = shown();
  const running = view.show(dot('three'));  // a layout starts, then the text goes back
  await view.show(dot('one'));
  await running;
  steps.overtaken = [...shown(), view.dot === dot('one')];
  await view.show(dot('four'));
  steps.newest = [...shown(), view.dot === dot('four')];
  await view.show(dot('five'), { current: () => false });  // newer text was typed meanwhile
  steps.typedOn = [...shown(), view.dot === dot('four')];
  await view.show(dot('five'));                            // and its graph came: the same
  steps.caughtUp = [...shown(), view.dot === dot('five')];
  return steps;
}
"""


def test_the_graph_pane_lays_out_only_what_the_shown_layout_cannot_show(ide_page):
    steps = ide_page.evaluate(GRAPH_VIEW)
    assert steps["first"] == [1, "one"]
    assert steps["superseded"] == [1, "two"]        # the label written in, no layout
    assert steps["back"] == [1, "one"]              # written back, no layout
    assert steps["overtaken"] == [1, "one", True]   # the layout of "three" is dropped
    assert steps["newest"] == [2, "four", True]
    # a layout done after newer text was typed is not put in (the label is written in at once)
    assert steps["typedOn"] == [2, "five", True]
    assert steps["caughtUp"] == [3, "five", True]     # the graph of the newer text is laid out
