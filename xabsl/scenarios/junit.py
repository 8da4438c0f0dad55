"""JUnit XML for CI: one test case per scenario, failed when its pass rate is below `pass_rate`.

The layout is the common one CI servers read (Jenkins, GitLab, GitHub test reporters):
`<testsuites><testsuite><testcase classname name time><failure message>...`. Each case's
`system-out` lists every seed's outcome, so a report shows which seeds failed and why.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from xabsl.atomic import write_atomic

from .runner import ScenarioResult


def junit_xml(results: list[ScenarioResult], relative_to: Path | None = None) -> str:
    """The JUnit XML document for these results."""
    failures = sum(not r.passed for r in results)
    total_time = f"{sum(r.wall_seconds for r in results):.3f}"
    root = ET.Element("testsuites", name="xabsl scenarios", tests=str(len(results)),
                      failures=str(failures), errors="0", time=total_time)
    suite = ET.SubElement(root, "testsuite", name="xabsl test", tests=str(len(results)),
                          failures=str(failures), errors="0", skipped="0", time=total_time)
    for r in results:
        path = r.scenario.path
        if relative_to is not None:
            try:
                path = path.resolve().relative_to(relative_to.resolve())
            except ValueError:
                pass
        case = ET.SubElement(suite, "testcase", classname=".".join(path.with_suffix("").parts),
                             name=r.scenario.name, time=f"{r.wall_seconds:.3f}", file=str(path))
        props = ET.SubElement(case, "properties")
        ET.SubElement(props, "property", name="pass_rate", value=f"{r.rate:.3f}")
        ET.SubElement(props, "property", name="required_pass_rate", value=f"{r.scenario.pass_rate:.3f}")
        ET.SubElement(props, "property", name="seeds", value=" ".join(str(s.seed) for s in r.seeds))
        if not r.passed:
            first = r.report().splitlines()[0]
            failure = ET.SubElement(case, "failure", message=first, type="pass_rate")
            failure.text = r.report()
        out = ET.SubElement(case, "system-out")
        out.text = "\n".join(
            f"seed {s.seed}: {'passed' if s.passed else 'failed'}" +
            "".join(f"; {c.name}: {c.detail}" for c in s.checks) for s in r.seeds)
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def write_junit(path: Path, results: list[ScenarioResult], relative_to: Path | None = None) -> None:
    """Writes the JUnit XML atomically (a reader never sees half a report)."""
    write_atomic(path, junit_xml(results, relative_to))
