"""Debian's chromium, headless, driven over its chromedriver with Selenium: how the live view's pages are opened
by their tests (tests/test_view_in_browser.py) and their benchmark (benchmarks/bench_view.py).

Started as the machine's closed network needs it: no background networking, no component updates, no sync, a
new empty profile; the performance log on, so a caller sees every request the page made.
"""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

PAGE_WAIT_S = 60  # every wait for a page's script is bounded by this
MISSING = ("the live view's browser needs Debian's chromium and chromium-driver (apt-get install chromium "
           "chromium-driver; scripts/bootstrap.sh does it where apt-get is available)")


def browser_available() -> bool:
    """Whether chromium and chromedriver are on PATH."""
    return bool(shutil.which("chromium") and shutil.which("chromedriver"))


def headless_chromium(width: int = 1400, height: int = 700, profile: Path | None = None):
    """A Selenium session of headless chromium with a ``width`` x ``height`` window; RuntimeError naming what
    to install if chromium or chromedriver is missing."""
    if not browser_available():
        raise RuntimeError(MISSING)
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    options = Options()
    options.binary_location = shutil.which("chromium")
    for argument in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                     "--disable-background-networking", "--disable-component-update", "--disable-sync",
                     f"--window-size={width},{height}", f"--user-data-dir={profile or tempfile.mkdtemp()}"):
        options.add_argument(argument)
    options.set_capability("goog:loggingPrefs", {"performance": "ALL"})
    session = webdriver.Chrome(service=Service(executable_path=shutil.which("chromedriver")), options=options)
    session.set_script_timeout(PAGE_WAIT_S)
    return session


def open_page(session, page: Path) -> None:
    """Open a page from disk (its earlier requests dropped from the log) and wait until its replay is ready."""
    session.get("about:blank")
    session.get_log("performance")
    session.get(page.resolve().as_uri())
    session.execute_async_script("const done = arguments[arguments.length - 1]; "
                                 "window.replayReady.then(() => done(true));")


def after_frames(session, count: int) -> dict:
    """The page's replay state after ``count`` more animation frames."""
    return session.execute_async_script(
        "const done = arguments[arguments.length - 1]; let n = arguments[0];"
        "const next = () => (--n > 0 ? requestAnimationFrame(next) : done(replay.state()));"
        "requestAnimationFrame(next);", count)
