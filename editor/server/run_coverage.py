"""Coverage in the run view: the live run's counts and the coverage files of the project.

The live run is counted by `xabsl.sim.coverage.CoverageRecorder`, the code `xabsl test
--coverage` counts scenario runs with, so the run view paints both alike: a report is one entry of
a coverage file (docs/scenarios.md: per option the states with their visits and the transitions
taken, and the states never visited).
"""
from __future__ import annotations

from pathlib import Path

from xabsl.sim.coverage import CoverageFileError, CoverageRecorder, read_document

from .project import Project


def live_report(recorder: CoverageRecorder, sim, team: str, root: Path) -> dict | None:
    """The counts of team `team` in the live run so far (None: the team runs no XABSL behavior)."""
    if sim is not None:
        recorder.track(sim)
    counts = recorder.coverage.team(team)
    return None if counts is None else counts.entry(root)


def file_report(project: Project, rel: str, team: str) -> dict:
    """The entry of the project's behavior in coverage file `rel` (project-relative): the one of
    team `team`, or else the first; with `file`, the file's path. Raises ProjectError for a path
    outside the project or a missing file, CoverageFileError for a file that is not a coverage
    file or holds no coverage of the project's behavior."""
    target = project.resolve(rel, suffixes=(".json",))
    document = read_document(target, rel)
    behavior = project.agents_file.resolve()
    entries = [e for e in document["coverage"] if _names(target.parent, e["behavior"], behavior)]
    if not entries:
        found = ", ".join(sorted({e["behavior"] for e in document["coverage"]})) or "nothing"
        raise CoverageFileError(f"{rel}: no coverage of this project's behavior "
                                f"({project.relative(behavior) or behavior.name}); the file covers {found}")
    chosen = next((e for e in entries if e["team"] == team), entries[0])
    return {**chosen, "file": rel}


def _names(directory: Path, written: str, behavior: Path) -> bool:
    """Whether the path `written` in a coverage file in `directory` is the agents file `behavior`."""
    try:
        return (directory / written).resolve() == behavior
    except (OSError, ValueError):    # a NUL byte, a loop of links
        return False
