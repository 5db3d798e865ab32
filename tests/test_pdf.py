"""The book as one PDF (``make pdf``), built here in a temporary folder and read back with
poppler's tools: its length, the chapters in order, rendered math, the quizzes with their
answers, and the figures.

The single-page build and its printing take under a minute, so the test builds its own PDF
from the notebooks' stored outputs (as ``make pdf`` does) rather than reading
``_build/pdf/``. Without Chromium, Playwright or poppler-utils it skips with a message,
except under ``CI=true``, where it fails (``tools/ensure_tools.sh`` installs them).
"""

from __future__ import annotations

import importlib.util
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from PIL import Image

from ilcourse.quiz import QUIZ_DIR, load_quiz
from tests.conftest import missing
from tools.build_pdf import main_page
from tools.chromium import find_chromium

ROOT = Path(__file__).resolve().parents[1]
POPPLER = ("pdfinfo", "pdftotext", "pdftoppm", "pdfimages")


def _missing(reason: str):
    missing(
        reason,
        "the PDF test needs it: tools/ensure_tools.sh (as root) installs chromium, poppler-utils",
    )


def toc_files() -> list[Path]:
    """The book's pages in the order of ``_toc.yml``."""
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    names = [toc["root"]] + [entry["file"] for entry in toc.get("chapters", [])]
    return [next(ROOT.glob(f"{name}.*")) for name in names]


def markdown_sources(path: Path) -> list[str]:
    if path.suffix == ".md":
        return [path.read_text()]
    cells = json.loads(path.read_text())["cells"]
    return ["".join(c["source"]) for c in cells if c["cell_type"] == "markdown"]


def code_text() -> str:
    """Every code cell's source and text output: code may show TeX as it is."""
    parts = []
    for path in ROOT.glob("chapters/*.ipynb"):
        for cell in json.loads(path.read_text())["cells"]:
            if cell["cell_type"] == "code":
                parts.append("".join(cell["source"]))
                parts += [json.dumps(out) for out in cell.get("outputs", [])]
    return "\n".join(parts)


def title(path: Path) -> str:
    first = next(s for s in markdown_sources(path) if s.lstrip().startswith("# "))
    return first.lstrip()[2:].splitlines()[0].strip()


CODE = re.compile(r"```.*?```|`[^`\n]*`", re.DOTALL)
MATH = re.compile(r"\$\$(.+?)\$\$|\$([^$\n]+?)\$", re.DOTALL)


def tex_expressions() -> set[str]:
    """The TeX of the book's ``$...$`` and ``$$...$$`` math, from its Markdown and its quiz
    files, as the reader would see it if MathJax had not typeset it."""
    texts = [s for path in toc_files() for s in markdown_sources(path)]
    texts += [
        text
        for path in sorted(QUIZ_DIR.glob("*.yaml"))
        for q in load_quiz(path).questions
        for text in (q.question, q.explanation, *(c.text for c in q.choices))
    ]
    found = set()
    for text in texts:
        for m in MATH.finditer(CODE.sub("", text)):
            found.add(" ".join((m.group(1) or m.group(2)).split()))
    return found


def normalised(text: str) -> str:
    return " ".join(text.split())


def lead(text: str) -> str:
    """The first words of ``text``, up to its first math (which MathJax rewrites)."""
    return normalised(re.split(r"\$", text)[0])[:40].strip()


def words(text: str) -> str:
    """For a text that starts with math: its words after its last math (what survives
    typesetting), or "" if it has none."""
    after = normalised(re.split(r"\$", text)[-1])[:40].strip()
    return after if re.search(r"\w{3}", after) else ""


def run(*args) -> str:
    return subprocess.run(args, check=True, capture_output=True, text=True).stdout


@pytest.fixture(scope="module")
def book_pdf(tmp_path_factory) -> Path:
    for tool in POPPLER:
        if shutil.which(tool) is None:
            _missing(f"{tool} not found (Debian's poppler-utils)")
    if find_chromium() is None:
        _missing("no Chromium found")
    if importlib.util.find_spec("playwright") is None:
        _missing("playwright is not installed")
    out = tmp_path_factory.mktemp("pdf")
    jupyter_book = Path(sys.executable).with_name("jupyter-book")
    subprocess.run(
        [jupyter_book, "build", ROOT, "--builder", "singlehtml", "--path-output", out, "--quiet"],
        check=True,
        capture_output=True,
    )
    pdf = out / "ilcourse.pdf"
    # As make pdf runs it, in a process of its own: Playwright's sync API refuses to run where
    # an event loop is running, as the browser tests' session keeps one in this process.
    printing = subprocess.run(
        [sys.executable, "-m", "tools.build_pdf", out / "_build" / "singlehtml", pdf],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert printing.returncode == 0, f"tools.build_pdf failed:\n{printing.stderr}"
    return pdf


@pytest.fixture(scope="module")
def pdf_pages(book_pdf) -> list[str]:
    # (pdftotext ends every page with a form feed, the last one included)
    pages = run("pdftotext", book_pdf, "-").split("\f")[:-1]
    return [normalised(page) for page in pages]


@pytest.fixture(scope="module")
def pdf_text(pdf_pages) -> str:
    return " ".join(pdf_pages)


def chapter_texts(pages: list[str]) -> list[str]:
    """The text of each page of the book (as ``toc_files``), from the PDF page its title opens
    to the next one's; fails unless each starts a PDF page of its own, in order."""
    starts, page = [], 0
    for path in toc_files():
        heading = normalised(title(path))
        page = next((i for i in range(page, len(pages)) if pages[i].startswith(heading)), None)
        assert page is not None, f"{path.name}: no PDF page starts with {heading!r} (in order)"
        starts.append(page)
    ends = starts[1:] + [len(pages)]
    return [" ".join(pages[a:b]) for a, b in zip(starts, ends, strict=True)]


def test_the_pdf_has_a_sensible_number_of_pages(book_pdf, pdf_pages):
    n = len(toc_files())
    pages = int(re.search(r"^Pages:\s+(\d+)$", run("pdfinfo", book_pdf), re.M).group(1))
    assert pages == len(pdf_pages), "pdfinfo and pdftotext disagree on the page count"
    assert 5 * n <= pages <= 40 * n, f"{pages} pages for {n} pages of the book"


def test_every_chapter_starts_a_page_in_order(pdf_pages):
    assert len(chapter_texts(pdf_pages)) == len(toc_files())


def test_math_is_typeset_not_left_as_tex(pdf_text):
    code = normalised(code_text())
    checked = [tex for tex in tex_expressions() if f"${tex}$" not in code]
    assert len(checked) > 100, "too few math expressions found in the book's sources"
    raw = [
        tex
        for tex in checked
        if any(
            form in pdf_text for form in (f"${tex}$", f"\\({tex}\\)", f"$${tex}$$", f"\\[{tex}\\]")
        )
    ]
    assert raw == [], f"TeX left as text (MathJax did not typeset it): {raw[:5]}"


@pytest.mark.parametrize("path", sorted(QUIZ_DIR.glob("*.yaml")), ids=lambda p: p.name)
def test_each_quiz_prints_its_questions_then_its_answers_at_the_end_of_its_chapter(pdf_pages, path):
    quiz = load_quiz(path)
    chapter = toc_files().index(ROOT / "chapters" / f"{path.stem}.ipynb")
    text = chapter_texts(pdf_pages)[chapter]
    heading = f"Answers to quiz {quiz.chapter}"
    answers_at = text.find(heading)
    assert answers_at >= 0, f"no {heading!r} in chapter {quiz.chapter}"
    assert text.rfind("References") < answers_at, "the answers come before the chapter's end"
    starts = []
    for q in quiz.questions:
        asked = text.find(f"[{q.id}] {lead(q.question)}", 0, answers_at)
        assert asked >= 0, f"quiz {quiz.chapter}: question {q.id!r} not printed before the answers"
        starts.append(text.find(f"[{q.id}]", starts[-1] if starts else answers_at))
        assert starts[-1] >= 0, f"quiz {quiz.chapter}: no answer to {q.id!r} (in order)"
    for q, start, end in zip(quiz.questions, starts, starts[1:] + [len(text)], strict=True):
        rights = (
            [f"{q.answer:g}"]
            if q.type == "numeric"
            else [
                f"{n}. {lead(c.text)}"
                if re.search(r"\w{3}", lead(c.text))
                else (words(c.text) or f"{n}. ")
                for n, c in enumerate(q.choices, start=1)
                if c.correct
            ]
        )
        for right in rights:
            assert text.find(right, start, end) >= 0, f"{q.id}: right answer {right!r} missing"


def test_figures_are_in_the_pdf(book_pdf, pdf_pages, tmp_path):
    single = book_pdf.parent / "_build" / "singlehtml"
    html = (single / main_page(single)).read_text()
    listing = [line.split() for line in run("pdfimages", "-list", book_pdf).splitlines()[2:]]
    on_page = {int(row[0]) for row in listing if row[2] == "image"}
    images = sum(row[2] == "image" for row in listing)
    assert images >= html.count("<img"), f"{images} images in the PDF for {html.count('<img')}"
    captions = [i for i, text in enumerate(pdf_pages, 1) if re.search(r"Figure \d+\.\d+\.", text)]
    assert len(captions) >= len(toc_files()) - 2, "too few figure captions in the PDF"
    alone = [page for page in captions if not {page - 1, page} & on_page]
    assert alone == [], f"pages with a figure caption but no image on it or before it: {alone}"
    # Drawn by poppler, the first of those pages is an A4 page with ink on it.
    run(
        "pdftoppm",
        "-r",
        "40",
        "-png",
        "-f",
        str(captions[0]),
        "-l",
        str(captions[0]),
        book_pdf,
        tmp_path / "p",
    )
    (png,) = tmp_path.glob("p*.png")
    grey = np.asarray(Image.open(png).convert("L"), dtype=float)
    assert grey.shape == pytest.approx((468, 331), abs=2)  # A4 at 40 dpi
    assert (grey < 200).mean() > 0.02, f"page {captions[0]} is blank"


# Folders of the checkout that a book build does not read (environments, builds, caches).
NOT_BOOK = shutil.ignore_patterns(".git", ".venv", ".lockenv", "_build", ".*-env", "__pycache__")


def test_the_landing_page_links_the_pdf_only_when_it_is_built(book_pdf, tmp_path):
    """The HTML build of a copy of the book, with the PDF where ``make pdf`` writes it and then
    without it (an incremental build): the link and the copied file come and go with it."""
    source, out = tmp_path / "book", tmp_path / "out"
    shutil.copytree(ROOT, source, ignore=NOT_BOOK)
    pdf = source / "_build" / "pdf" / "ilcourse.pdf"
    pdf.parent.mkdir(parents=True)
    shutil.copy2(book_pdf, pdf)
    jupyter_book = Path(sys.executable).with_name("jupyter-book")
    build = [jupyter_book, "build", source, "--path-output", out, "--quiet"]
    site = out / "_build" / "html"
    link = 'href="ilcourse.pdf"'

    subprocess.run(build, check=True, capture_output=True)
    assert link in (site / "intro.html").read_text()
    assert (site / "ilcourse.pdf").read_bytes() == book_pdf.read_bytes()
    assert not any(link in p.read_text() for p in site.glob("chapters/*.html"))

    pdf.unlink()
    (site / "ilcourse.pdf").unlink()
    subprocess.run(build, check=True, capture_output=True)
    assert link not in (site / "intro.html").read_text()
    assert not (site / "ilcourse.pdf").exists()
