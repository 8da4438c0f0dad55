"""`--check`: find broken internal links in a generated site.

Every `.html` page is parsed; each `href`, `src` and `xlink:href` that is not an external URL
must name an existing file inside the site, and a `#fragment` must be an `id` (or `name`) on
the target page. The same check is used by the tests.
"""
from __future__ import annotations

from dataclasses import dataclass
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

_LINK_ATTRS = ("href", "src", "xlink:href")


@dataclass(frozen=True)
class BrokenLink:
    page: str        # root-relative page containing the link
    link: str        # the link as written
    reason: str

    def __str__(self) -> str:
        return f"{self.page}: {self.link}: {self.reason}"


class _PageScan(HTMLParser):
    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.ids: set[str] = set()
        self.links: list[str] = []

    def handle_starttag(self, tag, attrs):
        for key, value in attrs:
            if value is None:
                continue
            if key in ("id", "name") and (key == "id" or tag == "a"):
                self.ids.add(value)
            elif key in _LINK_ATTRS:
                self.links.append(value)

    handle_startendtag = handle_starttag


def scan_page(path: Path) -> tuple[set[str], list[str]]:
    """(ids, links) of one HTML page."""
    scan = _PageScan()
    scan.feed(path.read_text(encoding="utf-8"))
    scan.close()
    return scan.ids, scan.links


def _external(link: str) -> bool:
    parts = urlsplit(link)
    return bool(parts.scheme) or link.startswith("//")


def check_links(site: Path) -> tuple[list[BrokenLink], int]:
    """All broken internal links of the site in `site`, and the number of links checked."""
    site = site.resolve()
    pages = sorted(p for p in site.rglob("*.html"))
    scans = {p: scan_page(p) for p in pages}
    broken: list[BrokenLink] = []
    checked = 0
    for page, (_ids, links) in scans.items():
        rel_page = page.relative_to(site).as_posix()
        for link in links:
            if _external(link):
                continue
            checked += 1
            parts = urlsplit(link)
            target = (page.parent / unquote(parts.path)).resolve() if parts.path else page
            try:
                target.relative_to(site)
            except ValueError:
                broken.append(BrokenLink(rel_page, link, "points outside the site"))
                continue
            if not target.is_file():
                broken.append(BrokenLink(rel_page, link, "no such file"))
                continue
            if parts.fragment:
                ids = scans[target][0] if target in scans else None
                if ids is None:
                    broken.append(BrokenLink(rel_page, link, "anchor into a non-HTML file"))
                elif unquote(parts.fragment) not in ids:
                    broken.append(BrokenLink(rel_page, link, "no such anchor"))
    return broken, checked
