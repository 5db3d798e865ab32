"""Fixtures of the browser tests: the system Chromium through Playwright, and the built book on
localhost.

Without a Chromium the suite is skipped with a message, except under ``CI=true``, where a
missing browser fails it. Every request to anything but localhost is blocked, so the
tests also prove that the book works offline.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.conftest import missing
from tools.chromium import CHROMIUM_ARGS, block_the_network, find_chromium, serve

ROOT = Path(__file__).resolve().parents[2]
BUILD = ROOT / "_build" / "html"
SCREENSHOTS = ROOT / "_build" / "screenshots"


def _missing(reason: str):
    missing(reason, "the browser tests need it: tools/ensure_tools.sh (as root) installs Chromium")


@pytest.fixture(scope="session")
def chromium_path() -> str:
    path = find_chromium()
    if path is None:
        _missing("no Chromium found")
    return path


@pytest.fixture(scope="session")
def browser(chromium_path):
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        _missing("playwright is not installed")
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=chromium_path, args=CHROMIUM_ARGS)
        yield b
        b.close()


@pytest.fixture(scope="session")
def book_url():
    """Serve ``_build/html`` on a free localhost port for the session."""
    if not (BUILD / "index.html").is_file():
        pytest.fail("the book is not built: run `make book` (make test builds it before the tests)")
    with serve(BUILD) as url:
        yield url


@pytest.fixture
def offline_page(browser):
    """A page whose requests to anything but localhost are blocked; it records console errors and
    blocked requests."""
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    page = context.new_page()
    page.errors, page.blocked = [], []

    block_the_network(context, page.blocked)
    page.on(
        "console", lambda m: page.errors.append(f"console: {m.text}") if m.type == "error" else None
    )
    page.on("pageerror", lambda e: page.errors.append(f"page error: {e}"))
    yield page
    context.close()


@pytest.fixture(scope="session")
def screenshots() -> Path:
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    return SCREENSHOTS
