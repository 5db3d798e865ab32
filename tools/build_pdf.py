"""Print the single-page build of the book to one PDF with the system's headless Chromium.

``make pdf`` runs it as ``python -m tools.build_pdf`` after ``jupyter-book build . --builder
singlehtml``. The page is served on localhost and every other request is blocked (nothing is
downloaded, no browser either); the PDF is printed once MathJax has typeset every formula
and every image has loaded. ``_static/print.css`` (``_ext/pdf_book.py``) lays the page out
for paper; here each quiz's answers are moved to the end of its chapter.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

from tools.chromium import CHROMIUM_ARGS, block_the_network, find_chromium, serve

ROOT = Path(__file__).resolve().parents[1]
HTML_DIR = ROOT / "_build" / "singlehtml"
PDF_PATH = ROOT / "_build" / "pdf" / "ilcourse.pdf"
MARGIN = {"top": "16mm", "bottom": "18mm", "left": "15mm", "right": "15mm"}
FOOTER = (
    '<div style="width:100%;font-size:8pt;color:#555;text-align:center">'
    '<span class="pageNumber"></span> / <span class="totalPages"></span></div>'
)
# The page is laid out at the width of the printed text (A4 less the margins, in CSS pixels).
VIEWPORT = {"width": 680, "height": 960}
# Resolves once every image has loaded (or failed), MathJax has typeset the page and the fonts
# are in; then shrinks each displayed formula wider than the text to fit (paper cannot scroll)
# and moves each quiz's answers to the end of its chapter. Returns what went wrong, or ''.
READY = """async () => {
  document.querySelectorAll('img[loading="lazy"]').forEach(img => { img.loading = 'eager'; });
  await Promise.all([...document.images].filter(img => !img.complete).map(img =>
    new Promise(done => {
      img.addEventListener('load', done);
      img.addEventListener('error', done);
    })));
  if (!(window.MathJax && MathJax.startup)) { return 'MathJax did not load'; }
  await MathJax.startup.promise;
  await document.fonts.ready;
  for (const math of document.querySelectorAll('mjx-container[display="true"]')) {
    const fit = math.clientWidth / math.scrollWidth;
    const size = parseFloat(getComputedStyle(math).fontSize);
    if (fit < 1) { math.style.fontSize = `${Math.floor(size * fit * 10) / 10}px`; }
  }
  for (const answers of document.querySelectorAll('.ilcourse-quiz-answers')) {
    const chapter = answers.closest('span[id^="document-"] + section');
    if (!chapter) { return 'a quiz outside every chapter'; }
    chapter.append(answers);
  }
  return '';
}"""


class PdfBuildError(RuntimeError):
    """The PDF cannot be printed here (no Chromium, no Playwright, no single-page build)."""


def main_page(html_dir: Path) -> str:
    """The single-page build's page: ``index.html``, or the page it redirects to.

    Raises
    ------
    PdfBuildError
        If ``html_dir`` has no ``index.html``, or its page holds no chapters (it is not a
        single-page build).
    """
    index = html_dir / "index.html"
    if not index.is_file():
        raise PdfBuildError(
            f"html_dir: no index.html in {html_dir}; "
            "build it first: jupyter-book build . --builder singlehtml"
        )
    redirect = re.search(r'http-equiv="Refresh" content="0; url=([^"]+)"', index.read_text())
    page = redirect.group(1) if redirect else "index.html"
    if 'id="document-' not in (html_dir / page).read_text():
        raise PdfBuildError(
            f"html_dir: {html_dir / page} is not a single-page build (no chapters in it); "
            "build it with: jupyter-book build . --builder singlehtml"
        )
    return page


def print_pdf(html_dir: str | Path = HTML_DIR, pdf_path: str | Path = PDF_PATH) -> list[str]:
    """Print the single-page build in ``html_dir`` to ``pdf_path`` (A4, page numbers in the
    footer); returns the URLs that the page tried to reach outside localhost (blocked).

    Raises
    ------
    PdfBuildError
        If Playwright or the system's Chromium is missing, ``html_dir`` is not a single-page
        build, MathJax did not load (offline math needs tools/fetch_assets.sh) or a quiz's
        answers cannot be moved to the end of its chapter.
    """
    html_dir, pdf_path = Path(html_dir), Path(pdf_path)
    page_name = main_page(html_dir)
    chromium = find_chromium()
    if chromium is None:
        raise PdfBuildError(
            "no Chromium found: install Debian's chromium (tools/ensure_tools.sh, as root)"
        )
    try:
        from playwright.sync_api import sync_playwright
    except ImportError as err:
        raise PdfBuildError(
            "playwright is not installed (it is in requirements.txt: run make book)"
        ) from err
    pdf_path.parent.mkdir(parents=True, exist_ok=True)
    blocked: list[str] = []
    with serve(html_dir) as url, sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
        try:
            context = browser.new_context(viewport=VIEWPORT)
            block_the_network(context, blocked)
            page = context.new_page()
            page.emulate_media(media="print")
            page.goto(url + page_name, wait_until="networkidle", timeout=180_000)
            problem = page.evaluate(READY)
            if problem:
                raise PdfBuildError(f"{url + page_name}: {problem}")
            page.pdf(
                path=str(pdf_path),
                format="A4",
                margin=MARGIN,
                print_background=True,
                display_header_footer=True,
                header_template="<span></span>",
                footer_template=FOOTER,
            )
        finally:
            browser.close()
    return blocked


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("html_dir", nargs="?", type=Path, default=HTML_DIR)
    parser.add_argument("pdf_path", nargs="?", type=Path, default=PDF_PATH)
    args = parser.parse_args(argv)
    try:
        blocked = print_pdf(args.html_dir, args.pdf_path)
    except PdfBuildError as err:
        print(f"build_pdf: {err}", file=sys.stderr)
        return 1
    for request in blocked:
        print(f"build_pdf: blocked a request to {request}", file=sys.stderr)
    if blocked:
        print(
            "build_pdf: the page needs the network; the PDF may miss what it asked for",
            file=sys.stderr,
        )
        return 1
    print(f"PDF: {args.pdf_path.resolve()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
