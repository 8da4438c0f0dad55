"""Fixtures shared by every test suite: one headless Chromium for the whole session.

Debian's chromium driven by Python Playwright (no downloaded browser). Playwright's sync API may
run only once per process, so the docs and the editor tests share this one browser. Without it the
browser tests fail (scripts/setup installs it); `-m "not browser"` leaves them out on purpose.
"""
from __future__ import annotations

from pathlib import Path

import pytest

CHROMIUM = "/usr/bin/chromium"
# Without the background-networking flags Chromium keeps trying to reach the network at start.
CHROMIUM_ARGS = ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--no-first-run", "--disable-sync"]


@pytest.fixture(scope="session")
def chromium():
    if not Path(CHROMIUM).exists():
        pytest.fail(f"Debian chromium is not installed at {CHROMIUM}: run scripts/setup, "
                    "or leave the browser tests out with -m 'not browser'")
    from playwright import sync_api
    with sync_api.sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield browser
        browser.close()


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """A test that skips fails: a missing tool or fixture is a failure here, never a skip
    (tests/test_no_hidden_skips.py keeps skips out of the source; this catches the ones a library
    raises at run time)."""
    outcome = yield
    report = outcome.get_result()
    if report.skipped:
        report.outcome = "failed"
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else report.longrepr
        report.longrepr = f"skipped, which counts as a failure: {reason}"
