"""Digest back end: the `OUT.ic.sha256` file written beside the intermediate code.

The intermediate-code format has no room for a checksum, and a damaged file can still parse (a
flipped bit turns one name into another). The engine's loader takes the expected digest
(`LoadOptions::expectedSha256`, `Engine.load(..., sha256=...)`) and refuses a mismatch. The file
is in `sha256sum` format, so `sha256sum -c OUT.ic.sha256` checks it too.
"""
from __future__ import annotations

import hashlib


def digest_path_for(ic_path):
    """Where the digest of the intermediate code at `ic_path` is written (`OUT.ic` -> `OUT.ic.sha256`)."""
    return ic_path.with_name(ic_path.name + ".sha256")


def emit_ic_digest(ic_text: str, ic_name: str) -> str:
    """`<hex digest>  <ic_name>` and a LF, over the UTF-8 bytes the compiler writes."""
    return f"{hashlib.sha256(ic_text.encode('utf-8')).hexdigest()}  {ic_name}\n"
