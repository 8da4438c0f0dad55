"""The documentation site: every page of a Model rendered to bytes (editor plan, section 3).

`build_site(model, sources)` returns `{root-relative path: bytes}`; nothing is written here (see
`docs_gen.output`). Pages: the index, one page per agent (option tree), per option (parameters,
state machine, per state its actions, decision-tree graph and pseudo code), per symbol namespace,
per basic-behavior namespace, per source file (highlighted), indexes of options and of all
names, the call graph and a search page. Output is deterministic: Model order only, no
timestamps, stable graph ids.
"""
from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Mapping

from jinja2 import Environment, PackageLoader, StrictUndefined
from markupsafe import Markup, escape

from xabsl.compiler import graphs as G
from xabsl.compiler import model as M

from . import pseudocode as P
from .sitemap import NO_NAMESPACE, SiteMap, namespace_key, relative
from .xref import UsageIndex

Progress = Callable[[int, int, str], None]
"""`progress(done, total, what)`, called while pages are rendered."""

STATIC_FILES = ("style.css", "search.js")


def _environment() -> Environment:
    env = Environment(loader=PackageLoader("docs_gen", "templates"), autoescape=True,
                      undefined=StrictUndefined, trim_blocks=True, lstrip_blocks=True,
                      keep_trailing_newline=True)
    env.filters["first_sentence"] = _first_sentence
    env.filters["paragraphs"] = lambda text: [p.strip() for p in re.split(r"\n\s*\n", _clean_description(text)) if p.strip()]
    return env


_SENTENCE_END = re.compile(r"[.!?](?=\s+[A-Z])")


def _first_sentence(text: str) -> str:
    """The first sentence of a description (a period followed by a capitalised word ends it)."""
    text = " ".join(_clean_description(text).split())
    match = _SENTENCE_END.search(text)
    return text[: match.end()] if match else text


def _clean_description(text: str) -> str:
    """A doc comment's text for display: the leading `*` of continuation lines removed (the
    language keeps them verbatim, spec 1.3)."""
    lines = (text or "").splitlines()
    return "\n".join([lines[0]] + [re.sub(r"^\s*\*( |$)", "", line) for line in lines[1:]]) if lines else ""


class PageLinks:
    """Links of one page: `link(obj, text)` -> `<a>` HTML; implements `pseudocode.Linker`."""

    def __init__(self, sitemap: SiteMap, page: str):
        self.sitemap = sitemap
        self.page = page

    def href(self, obj: object) -> str | None:
        """The URL of a declaration relative to this page, or None."""
        return self.sitemap.href(obj, self.page)

    def rel(self, root_relative: str) -> str:
        """A root-relative site path made relative to this page."""
        return relative(root_relative, self.page)

    def source(self, span) -> str | None:
        """The URL of the source line of a span, relative to this page, or None."""
        url = self.sitemap.source_url(span)
        return relative(url, self.page) if url else None

    def __call__(self, obj: object, text: str | None = None) -> str:
        if isinstance(obj, M.OptionHeader):   # a call's callee: the option, with its description
            obj = self.sitemap.model.options.get(obj.name, obj)
        if text is None:
            text = getattr(obj, "name", None) or str(obj)
        kind = P.kind_of(obj)
        href = self.href(obj)
        title = getattr(obj, "description", "") or ""
        title_attr = f' title="{escape(_first_sentence(title))}"' if title else ""
        if href is None:
            return f'<span class="ref ref-{kind}"{title_attr}>{escape(text)}</span>'
        return f'<a class="ref ref-{kind}" href="{escape(href)}"{title_attr}>{escape(text)}</a>'

    def markup(self, obj: object, text: str | None = None) -> Markup:
        """As calling the object, marked safe for templates."""
        return Markup(self(obj, text))


class PreviewLinks(PageLinks):
    """Links of the editor preview: states link inside the fragment, everything else carries a
    `data-ref="kind:name"` attribute for the editor to resolve (href `#`)."""

    def __init__(self, sitemap: SiteMap, option: M.Option):
        super().__init__(sitemap, f"options/{option.name}.html")
        self.option = option

    def href(self, obj: object) -> str | None:
        if isinstance(obj, (M.State, M.Parameter)) and self.sitemap.url(obj) and \
                self.sitemap.url(obj).startswith(self.page + "#"):
            return super().href(obj)
        return "#"

    def source(self, span) -> str | None:
        return None

    def __call__(self, obj: object, text: str | None = None) -> str:
        html = super().__call__(obj, text)
        name = getattr(obj, "qualified", None) if isinstance(obj, (M.Parameter, M.EnumElement)) else None
        name = name or getattr(obj, "name", None) or getattr(obj, "value", "")
        return html.replace(' class="ref', f' data-ref="{escape(P.kind_of(obj))}:{escape(name)}" class="ref', 1)


def _graph_links(sitemap: SiteMap, page: str, model: M.Model) -> G.Links:
    def option_url(name: str) -> str | None:
        option = model.options.get(name)
        return sitemap.href(option, page) if option is not None else None

    def behavior_url(name: str) -> str | None:
        behavior = model.basic_behaviors.get(name)
        return sitemap.href(behavior, page) if behavior is not None else None

    def state_url(option_name: str, name: str) -> str | None:
        option = model.options.get(option_name)
        state = option.state(name) if option else None
        return sitemap.href(state, page) if state is not None else None

    def agent_url(name: str) -> str | None:
        agent = model.agent(name)
        return sitemap.href(agent, page) if agent is not None else None

    return G.Links(option=option_url, behavior=behavior_url, state=state_url, agent=agent_url)


@dataclass
class _Graph:
    dot: str
    svg: str = ""


class _Graphs:
    """Collects DOT first and renders all of it in one parallel batch."""

    def __init__(self) -> None:
        self._items: dict[str, _Graph] = {}

    def add(self, key: str, dot: str) -> None:
        """Queue a graph under a key."""
        self._items[key] = _Graph(dot)

    def render(self, jobs: int) -> None:
        """Render every queued graph (batched, `jobs` Graphviz processes)."""
        items = list(self._items.values())
        for item, svg in zip(items, G.render_svgs([i.dot for i in items], inline=True, jobs=jobs)):
            item.svg = svg

    def svg(self, key: str) -> Markup:
        """The inline SVG of a rendered graph."""
        return Markup(self._items[key].svg)

    def svg_if_any(self, key: str, id_prefix: str = "") -> Markup | None:
        """The inline SVG of a rendered graph, or None; `id_prefix` goes before every element id
        (a second drawing of a graph on the same page keeps the page's ids unique)."""
        item = self._items.get(key)
        if item is None:
            return None
        return Markup(item.svg.replace(' id="', f' id="{id_prefix}') if id_prefix else item.svg)

    def __len__(self) -> int:
        return len(self._items)


def _namespaces(model: M.Model, kind: M.NamespaceKind) -> list[tuple[str, M.Namespace | None]]:
    """(page key, namespace) of every namespace of one kind, in source order; declarations
    without a namespace come last under `NO_NAMESPACE`."""
    return [(ns.name, ns) for ns in model.namespaces if ns.kind is kind]


def _add_expanded(graphs: _Graphs, model: M.Model, option: M.Option, links: G.Links) -> None:
    """An option with a common decision also gets the drawing of it from every state, which the
    page's switch shows instead of the "any state" node."""
    if option.common_decision is not None:
        graphs.add(f"option-expanded:{option.name}",
                   G.option_graph_dot(model, option.name, links=links, expand_common=True))


def _option_context(model: M.Model, option: M.Option, links: PageLinks, graphs: _Graphs,
                    usage: UsageIndex) -> dict:
    states = []
    for state in option.states:
        calls = [a for a in option.actions_of(state) if not isinstance(a, M.Assign)]
        states.append(dict(
            state=state,
            decision=P.decision_html(option, state, links),
            actions=P.actions_html(option, state, links),
            calls=calls,
            graph=graphs.svg(f"decision:{option.name}:{state.name}"),
        ))
    callees = model.callees(option)
    agents = [a for a in model.agents if a.root is option.header]
    return dict(option=option, states=states, graph=graphs.svg(f"option:{option.name}"),
                expanded_graph=graphs.svg_if_any(f"option-expanded:{option.name}", "expanded-"),
                uses=usage.uses(option), callees=callees, root_of=agents)


def _search_entries(model: M.Model, sitemap: SiteMap) -> list[dict]:
    entries = []

    def add(obj, kind: str, name: str, description: str = "", context: str = "") -> None:
        url = sitemap.url(obj)
        if url:
            entries.append({"n": name, "k": kind, "u": url, "d": _first_sentence(description),
                            **({"c": context} if context else {})})

    for agent in model.agents:
        add(agent, "agent", agent.name, agent.title or agent.description)
    for option in model.options.values():
        add(option, "option", option.name, option.description)
        for state in option.states:
            add(state, "state", state.name, "", option.name)
        for param in option.params:
            add(param, "parameter", "@" + param.name, param.description, option.name)
    for enumeration in model.enumerations.values():
        add(enumeration, "enum", enumeration.name, enumeration.description)
        for element in enumeration.elements:
            add(element, "element", element.qualified, "")
    for symbol in model.input_symbols:
        add(symbol, "input", symbol.name, symbol.description)
    for symbol in model.output_symbols:
        add(symbol, "internal" if symbol.internal else "output", symbol.name, symbol.description)
    for constant in model.constants.values():
        add(constant, "constant", constant.name, constant.description)
    for behavior in model.basic_behaviors.values():
        add(behavior, "behavior", behavior.name, behavior.description)
    return entries


def _source_texts(model: M.Model, sitemap: SiteMap, sources: Mapping | None) -> dict[Path, str]:
    texts: dict[Path, str] = {}
    for path in sitemap.source_files():
        source = (sources or {}).get(path)
        if source is None:
            try:
                texts[path] = Path(path).read_text(encoding="utf-8", errors="replace")
            except OSError:
                continue
        else:
            texts[path] = source if isinstance(source, str) else source.text
    return texts


def _highlight(text: str) -> str:
    from pygments import highlight
    from pygments.formatters import HtmlFormatter
    from xabsl.highlight import XabslLexer
    return highlight(text, XabslLexer(), HtmlFormatter(lineanchors="L", anchorlinenos=True,
                                                        linenos="table", cssclass="source"))


def _pygments_css() -> str:
    from pygments.formatters import HtmlFormatter
    return HtmlFormatter(style="default").get_style_defs(".source")


class _Site:
    def __init__(self, model: M.Model, sources: Mapping | None, progress: Progress | None, jobs: int):
        self.model = model
        self.sitemap = SiteMap(model)
        self.usage = UsageIndex(model)
        self.env = _environment()
        self.progress = progress
        self.jobs = jobs
        self.sources = _source_texts(model, self.sitemap, sources)
        # only files whose text is available get a listing (and source links)
        self.sitemap.source_pages = {path: url for path, url in self.sitemap.source_pages.items()
                                     if path in self.sources}
        self.files: dict[str, bytes] = {}
        self._menus: dict[str, Markup] = {}
        symbol_keys = set(self.sitemap.symbol_pages)
        behavior_keys = set(self.sitemap.behavior_pages)
        self.symbol_namespaces = [(k, ns) for k, ns in _namespaces(model, M.NamespaceKind.SYMBOLS)
                                  if k in symbol_keys]
        self.symbol_namespaces += [(k, None) for k in self.sitemap.symbol_pages
                                   if k not in {n for n, _ in self.symbol_namespaces}]
        self.behavior_namespaces = [(k, ns) for k, ns in _namespaces(model, M.NamespaceKind.BEHAVIORS)
                                    if k in behavior_keys]
        self.behavior_namespaces += [(k, None) for k in self.sitemap.behavior_pages
                                     if k not in {n for n, _ in self.behavior_namespaces}]

    # -- helpers --------------------------------------------------------------------------------

    def _render(self, template: str, page: str, title: str, **context) -> None:
        links = PageLinks(self.sitemap, page)
        html = self.env.get_template(template).render(
            page=page, title=title, link=links.markup, href=links.href, rel=links.rel,
            src=links.source, model=self.model, menu=self._menu(), menu_html=self._menu_html(page),
            usage=self.usage, site_title=self._site_title(), pseudo=P, **context)
        self.files[page] = html.encode("utf-8")

    def _site_title(self) -> str:
        return self.model.title or "XABSL behavior"

    def _menu_html(self, page: str) -> Markup:
        """The menu, rendered once per directory (its links only depend on the directory)."""
        directory = page.rpartition("/")[0]
        cached = self._menus.get(directory)
        if cached is None:
            links = PageLinks(self.sitemap, page)
            cached = self._menus[directory] = Markup(self.env.get_template("menu.html").render(
                directory=directory, link=links.markup, rel=links.rel, menu=self._menu(),
                site_title=self._site_title()))
        return cached

    def _menu(self) -> dict:
        return dict(agents=self.model.agents, options=list(self.model.options.values()),
                    symbols=self.symbol_namespaces, behaviors=self.behavior_namespaces,
                    symbol_page=lambda key: self.sitemap.symbol_pages[key],
                    behavior_page=lambda key: self.sitemap.behavior_pages[key],
                    no_namespace=NO_NAMESPACE)

    def _members(self, key: str, kinds: tuple) -> list:
        model = self.model
        pool: list = []
        if M.Enumeration in kinds:
            pool += [e for e in model.enumerations.values() if namespace_key(e.namespace) == key]
        if M.InputSymbol in kinds:
            pool += [s for s in model.input_symbols if namespace_key(s.namespace) == key]
        if M.OutputSymbol in kinds:
            pool += [s for s in model.output_symbols if namespace_key(s.namespace) == key]
        if M.Constant in kinds:
            pool += [c for c in model.constants.values() if namespace_key(c.namespace) == key]
        if M.BasicBehavior in kinds:
            pool += [b for b in model.basic_behaviors.values() if namespace_key(b.namespace) == key]
        return pool

    # -- build ----------------------------------------------------------------------------------

    def build(self) -> dict[str, bytes]:
        """Render every page and asset: `{root-relative path: bytes}`."""
        model = self.model
        graphs = _Graphs()
        for option in model.options.values():
            page = self.sitemap.url(option)
            glinks = _graph_links(self.sitemap, page, model)
            graphs.add(f"option:{option.name}", G.option_graph_dot(model, option.name, links=glinks))
            _add_expanded(graphs, model, option, glinks)
            for state in option.states:
                graphs.add(f"decision:{option.name}:{state.name}",
                           G.decision_tree_dot(model, option.name, state.name, links=glinks))
        for agent in model.agents:
            page = self.sitemap.url(agent)
            graphs.add(f"agent:{agent.name}",
                       G.agent_tree_dot(model, agent.name, links=_graph_links(self.sitemap, page, model)))
        graphs.add("callgraph", G.call_graph_dot(model, links=_graph_links(self.sitemap, "call-graph.html", model)))
        total = len(model.options) + len(model.agents) + len(self.sources) + \
            len(self.symbol_namespaces) + len(self.behavior_namespaces) + 6
        done = 0

        def tick(what: str) -> None:
            nonlocal done
            done += 1
            if self.progress:
                self.progress(done, total, what)

        if self.progress:
            self.progress(0, total, f"rendering {len(graphs)} graphs")
        graphs.render(self.jobs)
        tick("graphs")

        self._render("index.html", "index.html", "Overview",
                     symbol_namespaces=self.symbol_namespaces, behavior_namespaces=self.behavior_namespaces)
        tick("index")
        for agent in model.agents:
            page = self.sitemap.url(agent)
            reachable = G.reachable_options(model, agent.root) if agent.root is not None else []
            self._render("agent.html", page, f"Agent {agent.name}", agent=agent,
                         graph=graphs.svg(f"agent:{agent.name}"), reachable=reachable)
            tick(page)
        for option in model.options.values():
            page = self.sitemap.url(option)
            links = PageLinks(self.sitemap, page)
            self._render("option.html", page, f"Option {option.name}",
                         **_option_context(model, option, links, graphs, self.usage))
            tick(page)
        for key, namespace in self.symbol_namespaces:
            page = self.sitemap.symbol_pages[key]
            members = self._members(key, (M.Enumeration, M.InputSymbol, M.OutputSymbol, M.Constant))
            self._render("symbols.html", page, namespace.title if namespace and namespace.title else key,
                         namespace=namespace, key=key,
                         enumerations=[m for m in members if isinstance(m, M.Enumeration)],
                         inputs=[m for m in members if isinstance(m, M.InputSymbol)],
                         outputs=[m for m in members if isinstance(m, M.OutputSymbol) and not m.internal],
                         internals=[m for m in members if isinstance(m, M.OutputSymbol) and m.internal],
                         constants=[m for m in members if isinstance(m, M.Constant)])
            tick(page)
        for key, namespace in self.behavior_namespaces:
            page = self.sitemap.behavior_pages[key]
            self._render("behaviors.html", page, namespace.title if namespace and namespace.title else key,
                         namespace=namespace, key=key, behaviors=self._members(key, (M.BasicBehavior,)))
            tick(page)
        self._render("options_index.html", "all-options.html", "All options",
                     options=sorted(model.options.values(), key=lambda o: o.name))
        tick("options index")
        self._render("names_index.html", "all-names.html", "Index of names", entries=self._name_index())
        tick("names index")
        self._render("call_graph.html", "call-graph.html", "Call graph", graph=graphs.svg("callgraph"))
        tick("call graph")
        for path, text in self.sources.items():
            page = self.sitemap.source_pages[path]
            self._render("source.html", page, self.sitemap.source_label(path),
                         listing=Markup(_highlight(text)), path_label=self.sitemap.source_label(path))
            tick(page)
        self._render("search.html", "search.html", "Search")
        entries = _search_entries(model, self.sitemap)
        index_json = json.dumps(entries, ensure_ascii=False, separators=(",", ":"))
        self.files["search.json"] = (index_json + "\n").encode("utf-8")
        self.files["search-index.js"] = f"window.XABSL_SEARCH_INDEX = {index_json};\n".encode("utf-8")
        tick("search index")
        from importlib import resources
        static = resources.files("docs_gen").joinpath("static")
        for name in STATIC_FILES:
            self.files[f"static/{name}"] = static.joinpath(name).read_bytes()
        self.files["static/pygments.css"] = (_pygments_css() + "\n").encode("utf-8")
        return self.files

    def _name_index(self) -> list[tuple[str, str, object]]:
        model = self.model
        entries: list[tuple[str, str, object]] = []
        entries += [(a.name, "agent", a) for a in model.agents]
        entries += [(o.name, "option", o) for o in model.options.values()]
        entries += [(e.name, "enumeration", e) for e in model.enumerations.values()]
        entries += [(s.name, "input symbol", s) for s in model.input_symbols]
        entries += [(s.name, "internal symbol" if s.internal else "output symbol", s) for s in model.output_symbols]
        entries += [(c.name, "constant", c) for c in model.constants.values()]
        entries += [(b.name, "basic behavior", b) for b in model.basic_behaviors.values()]
        return sorted(entries, key=lambda e: (e[0].lower(), e[0], e[1]))


def build_site(model: M.Model, sources: Mapping | None = None, *, progress: Progress | None = None,
               jobs: int = 2) -> dict[str, bytes]:
    """Render the documentation of a Model: `{root-relative path: bytes}`, deterministic.

    `sources` maps file paths to `SourceFile`s or texts (as `CompileResult.sources`); files not
    in it are read from disk. Graphs are rendered with Graphviz in `jobs` parallel processes
    (raises `xabsl.compiler.graphs.GraphvizMissing` without Graphviz).
    """
    return _Site(model, sources, progress, jobs).build()


def render_option_preview(model: M.Model, option_name: str) -> str:
    """One option page as a self-contained HTML fragment for the editor's preview pane.

    The fragment is a `<div class="xabsl-doc-preview doc">` with its own `<style>` (colour
    variables scoped to the fragment), the state-machine
    SVG (state nodes link to `#state-<name>` inside the fragment; node ids are those of
    `option_graph_dot`), and the text of the option page. Links to other declarations have
    `href="#"` and `data-ref="<kind>:<name>"` (kinds: option, behavior, input, output, internal,
    constant, enum, element, parameter) for the editor to resolve. Raises KeyError for an
    unknown option and `GraphvizMissing` without Graphviz.
    """
    option = model.options.get(option_name)
    if option is None:
        raise KeyError(f"no option named {option_name!r}")
    sitemap = SiteMap(model)
    links = PreviewLinks(sitemap, option)
    graphs = _Graphs()
    state_links = G.Links(state=lambda _o, name: f"#state-{name}")
    graphs.add(f"option:{option.name}", G.option_graph_dot(model, option.name, links=state_links))
    _add_expanded(graphs, model, option, state_links)
    for state in option.states:
        graphs.add(f"decision:{option.name}:{state.name}",
                   G.decision_tree_dot(model, option.name, state.name, links=state_links))
    graphs.render(jobs=2)
    env = _environment()
    from importlib import resources
    css = resources.files("docs_gen").joinpath("static", "style.css").read_text(encoding="utf-8")
    context = _option_context(model, option, links, graphs, UsageIndex(model))
    body = env.get_template("option_body.html").render(
        link=links.markup, href=links.href, src=links.source, pseudo=P, preview=True, **context)
    # scope the colour variables to the fragment, so the host page's own are not overridden
    css = css.replace(":root", ".xabsl-doc-preview")
    return (f'<div class="xabsl-doc-preview doc">\n<style>\n{css}</style>\n{body}</div>\n')
