"""`--check`: find broken internal links in a generated site.

Every `.html` page is parsed; each `href`, `src` and `xlink:href` that is not an external URL
must name an existing file inside the site, and a `#fragment` must be an `id` (or `name`) on
the target page. The same check is used by the tests.
"""
from __future__ import annotations

import posixpath
from dataclasses import dataclass
import html
import re
from pathlib import Path
from urllib.parse import unquote, urlsplit

_LINK_ATTRS = ("href", "src", "xlink:href")


@dataclass(frozen=True)
class BrokenLink:
    """A link that does not resolve inside the site."""
    page: str        # root-relative page containing the link
    link: str        # the link as written
    reason: str

    def __str__(self) -> str:
        return f"{self.page}: {self.link}: {self.reason}"


# The generator writes every attribute with double quotes, and text never contains a raw `"`
# (it is escaped), so a scan for ` attr="value"` finds exactly the attributes of the tags. It is
# ten times faster than a full HTML parse; the tests walk the site with `html.parser` as well.
_ATTR = re.compile(r'\s(id|name|href|src|xlink:href)="([^"]*)"')


def scan_page(path: Path) -> tuple[set[str], list[str]]:
    """(ids, links) of one HTML page; attribute values are HTML-unescaped."""
    ids: set[str] = set()
    links: list[str] = []
    for key, value in _ATTR.findall(path.read_text(encoding="utf-8")):
        value = html.unescape(value) if "&" in value else value
        if key in ("id", "name"):
            ids.add(value)
        elif value:
            links.append(value)
    return ids, links


def _external(link: str) -> bool:
    parts = urlsplit(link)
    return bool(parts.scheme) or link.startswith("//")


def check_links(site: Path) -> tuple[list[BrokenLink], int]:
    """All broken internal links of the site in `site`, and the number of links checked."""
    site = site.resolve()
    files = {p.relative_to(site).as_posix() for p in site.rglob("*") if p.is_file()}
    scans = {rel: scan_page(site / rel) for rel in sorted(files) if rel.endswith(".html")}
    broken: list[BrokenLink] = []
    checked = 0
    for rel_page, (_ids, links) in scans.items():
        page_dir = posixpath.dirname(rel_page)
        for link in links:
            if _external(link):
                continue
            checked += 1
            parts = urlsplit(link)
            if parts.path:
                target = posixpath.normpath(posixpath.join(page_dir, unquote(parts.path)))
            else:
                target = rel_page
            if target == ".." or target.startswith("../") or target.startswith("/"):
                broken.append(BrokenLink(rel_page, link, "points outside the site"))
                continue
            if target not in files:
                broken.append(BrokenLink(rel_page, link, "no such file"))
                continue
            if parts.fragment:
                scan = scans.get(target)
                if scan is None:
                    broken.append(BrokenLink(rel_page, link, "anchor into a non-HTML file"))
                elif unquote(parts.fragment) not in scan[0]:
                    broken.append(BrokenLink(rel_page, link, "no such anchor"))
    return broken, checked
