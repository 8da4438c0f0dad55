"""Where everything lives in the generated site: a page and an anchor for every Model object.

Pages are addressed by root-relative paths (`options/go_to_ball.html`); a page's links are made
relative with `SiteMap.href(obj, from_page)`, so the site works from any directory and from
`file://`. Anchors are unique per page: when two declarations would get the same anchor (value
symbols of different types may share a name, spec 3.11) the later one gets a numeric suffix.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from xabsl.compiler import model as M

# The collection of declarations without a namespace; `-` cannot start an XABSL name.
NO_NAMESPACE = "-global"


@dataclass(frozen=True)
class Location:
    """A page (root-relative POSIX path) and an anchor on it (empty for the page itself)."""
    page: str
    anchor: str = ""

    @property
    def url(self) -> str:
        """`page#anchor`, or the page alone."""
        return f"{self.page}#{self.anchor}" if self.anchor else self.page


def relative(target: str, from_page: str) -> str:
    """The relative URL of root-relative `target` (may carry `#anchor`) seen from `from_page`.

    Same directory: the bare file name; otherwise up to the root and down again (always valid,
    not always the shortest)."""
    path, sep, anchor = target.partition("#")
    if path == from_page and sep:
        return "#" + anchor
    from_dir = from_page.rpartition("/")[0]
    target_dir, _, name = path.rpartition("/")
    if target_dir == from_dir:
        rel = name
    else:
        rel = "../" * (from_dir.count("/") + 1 if from_dir else 0) + path
    return rel + (sep + anchor if sep else "")


def namespace_key(namespace: M.Namespace | None) -> str:
    """The page key of a namespace (`NO_NAMESPACE` for none)."""
    return namespace.name if namespace is not None else NO_NAMESPACE


class SiteMap:
    """Assigns locations to the objects of a Model (by identity) and to its source files."""

    def __init__(self, model: M.Model, source_root: Path | None = None):
        self.model = model
        self.source_root = source_root or model.root_file.parent
        self._locations: dict[int, Location] = {}
        self._anchors: dict[str, set[str]] = {}
        self._keep: list[object] = []       # keeps registered objects alive (ids stay unique)
        self.symbol_pages: dict[str, str] = {}
        self.behavior_pages: dict[str, str] = {}
        self.source_pages: dict[Path, str] = {}
        self._build()

    # -- registration ---------------------------------------------------------------------------

    def _add(self, obj: object, page: str, anchor: str = "") -> None:
        if anchor:
            taken = self._anchors.setdefault(page, set())
            base, n = anchor, 1
            while anchor in taken:
                n += 1
                anchor = f"{base}-{n}"
            taken.add(anchor)
        self._locations[id(obj)] = Location(page, anchor)
        self._keep.append(obj)

    def _build(self) -> None:
        model = self.model
        for agent in model.agents:
            self._add(agent, f"agents/{agent.name}.html")
        for option in model.options.values():
            page = f"options/{option.name}.html"
            self._add(option, page)
            for param in option.params:
                self._add(param, page, f"param-{param.name}")
            for state in option.states:
                self._add(state, page, f"state-{state.name}")
        for enumeration in model.enumerations.values():
            page = self._symbol_page(enumeration.namespace)
            self._add(enumeration, page, f"enum-{enumeration.name}")
            for element in enumeration.elements:
                self._add(element, page, f"enum-{enumeration.name}-{element.name}")
        for symbol in model.input_symbols:
            page = self._symbol_page(symbol.namespace)
            self._add(symbol, page, f"input-{symbol.name}")
            for param in symbol.params:
                self._add(param, page, f"input-{symbol.name}-{param.name}")
        for symbol in model.output_symbols:
            page = self._symbol_page(symbol.namespace)
            self._add(symbol, page, f"{'internal' if symbol.internal else 'output'}-{symbol.name}")
        for constant in model.constants.values():
            self._add(constant, self._symbol_page(constant.namespace), f"const-{constant.name}")
        for behavior in model.basic_behaviors.values():
            page = self._behavior_page(behavior.namespace)
            self._add(behavior, page, f"behavior-{behavior.name}")
            for param in behavior.params:
                self._add(param, page, f"behavior-{behavior.name}-{param.name}")
        for path in self.source_files():
            self.source_pages[path] = f"source/{self._source_name(path)}.html"

    def _symbol_page(self, namespace: M.Namespace | None) -> str:
        key = namespace_key(namespace)
        return self.symbol_pages.setdefault(key, f"symbols/{key}.html")

    def _behavior_page(self, namespace: M.Namespace | None) -> str:
        key = namespace_key(namespace)
        return self.behavior_pages.setdefault(key, f"behaviors/{key}.html")

    def source_files(self) -> list[Path]:
        """The files of the compilation, in include order."""
        files = list(self.model.files)
        if self.model.root_file not in files:
            files.insert(0, self.model.root_file)
        return files

    def _source_name(self, path: Path) -> str:
        try:
            rel = Path(path).resolve().relative_to(Path(self.source_root).resolve())
            parts = rel.parts
        except ValueError:
            parts = ("_outside",) + tuple(p for p in Path(path).resolve().parts[1:])
        return "/".join(p if p not in ("..", ".") else "_up" for p in parts)

    def source_label(self, path: Path) -> str:
        """The path of a source file as shown in the site (relative to the agents file)."""
        return self._source_name(path)

    # -- queries --------------------------------------------------------------------------------

    def location(self, obj: object) -> Location | None:
        """Where an object is documented, or None."""
        return self._locations.get(id(obj))

    def url(self, obj: object) -> str | None:
        """Root-relative URL of an object, or None if it has no place in the site."""
        loc = self._locations.get(id(obj))
        return loc.url if loc else None

    def href(self, obj: object, from_page: str) -> str | None:
        """The URL of an object relative to `from_page`, or None."""
        url = self.url(obj)
        return relative(url, from_page) if url else None

    def source_url(self, span) -> str | None:
        """Root-relative URL of the source line where a span starts."""
        if span is None:
            return None
        page = self.source_pages.get(span.file)
        if page is None:
            for path, candidate in self.source_pages.items():
                if Path(path).resolve() == Path(span.file).resolve():
                    page = candidate
                    break
        return f"{page}#L-{span.line}" if page else None
