"""The headless Chromium that the browser tests and the PDF build drive through Playwright: the
system's browser (nothing downloads one), its launch arguments, a folder served on localhost,
and a browser context that reaches nothing but localhost.

Import it as ``tools.chromium`` from the repository's root (``python -m tools.build_pdf``;
pytest puts the root on the path).
"""

from __future__ import annotations

import contextlib
import functools
import http.server
import shutil
import threading
from collections.abc import Iterator
from pathlib import Path

CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
]
LOCAL_PREFIXES = ("http://127.0.0.1", "data:", "blob:")


def find_chromium() -> str | None:
    """The path of the system's Chromium (Debian's ``chromium``), or None if there is none."""
    return shutil.which("chromium") or shutil.which("chromium-browser")


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args) -> None:
        pass


@contextlib.contextmanager
def serve(directory: str | Path) -> Iterator[str]:
    """Serve ``directory`` on a free localhost port; yields its URL (ending in ``/``).

    Raises
    ------
    NotADirectoryError
        If ``directory`` is not a folder (the message gives the path).
    """
    directory = Path(directory)
    if not directory.is_dir():
        raise NotADirectoryError(f"directory: {directory} is not a folder")
    handler = functools.partial(_QuietHandler, directory=str(directory))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()


def block_the_network(context, blocked: list[str]) -> None:
    """Abort every request of the Playwright browser ``context`` to anything but localhost (and
    ``data:``/``blob:`` URLs), appending each aborted URL to ``blocked``."""

    def route(r) -> None:
        if r.request.url.startswith(LOCAL_PREFIXES):
            r.continue_()
        else:
            blocked.append(r.request.url)
            r.abort()

    context.route("**/*", route)
