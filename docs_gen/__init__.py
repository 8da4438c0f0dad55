"""`xabsl doc`: a static documentation site for a behavior (editor plan, section 3).

Front door: `generate_site(model, out_dir, sources)`, which renders the pages
(`docs_gen.site.build_site`) and writes them (`docs_gen.output.write_site`);
`check_links(out_dir)` for `--check`; `render_option_preview(model, option)` for the editor.
"""
from __future__ import annotations

from pathlib import Path
from typing import Mapping

from xabsl.compiler.model import Model

from .linkcheck import BrokenLink, check_links
from .output import MARKER, OutputDirectoryError, check_output_dir, write_site
from .site import Progress, build_site, render_option_preview


def generate_site(model: Model, out_dir: Path, sources: Mapping | None = None, *,
                  progress: Progress | None = None, jobs: int = 2) -> dict[str, bytes]:
    """Document `model` into `out_dir`; returns the files written (root-relative path -> bytes).

    Raises `OutputDirectoryError` before rendering anything if `out_dir` is neither new, empty,
    nor a previous output.
    """
    check_output_dir(out_dir)
    files = build_site(model, sources, progress=progress, jobs=jobs)
    write_site(out_dir, files)
    return files


__all__ = ["generate_site", "build_site", "render_option_preview", "check_links", "BrokenLink",
           "OutputDirectoryError", "MARKER"]
