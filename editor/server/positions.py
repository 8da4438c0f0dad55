"""Offsets between the analysis service and the browser.

Spans count Python characters (code points); CodeMirror counts UTF-16 code units. The two agree
for text without characters above U+FFFF, which is the common case and costs nothing here; for
other text a table maps one to the other. This is the only place the editor converts offsets.
"""
from __future__ import annotations

import bisect


class OffsetMap:
    """Converts between code-point offsets (spans) and UTF-16 offsets (CodeMirror) of one text."""

    def __init__(self, text: str):
        self.text = text
        # code-point offsets of the characters that take two UTF-16 units, in order
        self._wide = [i for i, ch in enumerate(text) if ord(ch) > 0xFFFF] if not text.isascii() else []

    def to_utf16(self, offset: int) -> int:
        if not self._wide:
            return offset
        return offset + bisect.bisect_left(self._wide, offset)

    def from_utf16(self, offset: int) -> int:
        if not self._wide:
            return max(0, min(offset, len(self.text)))
        lo, hi = 0, len(self.text)
        while lo < hi:  # the smallest code-point offset whose UTF-16 offset is >= offset
            mid = (lo + hi) // 2
            if self.to_utf16(mid) < offset:
                lo = mid + 1
            else:
                hi = mid
        return lo
