"""Sphinx extension of the course book: its print layout, and the link to the book as one PDF.

* Print: ``_static/print.css`` (Jupyter Book links every stylesheet in ``_static``; its rules
  are all ``@media print``) hides the navigation, the sidebars, the launch buttons and search,
  starts every chapter on a new page, keeps figures whole and wraps code.
  ``tools/build_pdf.py`` prints the single-page build with it, which picks each output's
  format as the HTML build does (``nb_mime_priority_overrides``: simulations show their
  kernel-free HTML, not an empty widget).
* The PDF: when ``_build/pdf/ilcourse.pdf`` (what ``make pdf`` writes) exists at the time of
  an HTML build, it is copied to the site's root and the landing page links it after its
  first paragraph; without it there is no link. The landing page is re-read whenever that
  changes, so an incremental build follows the PDF.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from docutils import nodes

PDF = Path("_build", "pdf", "ilcourse.pdf")
PDF_NAME = PDF.name


def single_page_like_html(app, config) -> None:
    overrides = list(config.nb_mime_priority_overrides)
    config.nb_mime_priority_overrides = overrides + [
        ("singlehtml", mime, priority) for builder, mime, priority in overrides if builder == "html"
    ]


def links_the_pdf(app) -> bool:
    """Whether this build links the PDF: an HTML build (not the single page the PDF is printed
    from) with the PDF present."""
    return app.builder.name == "html" and (Path(app.srcdir) / PDF).is_file()


def reread_landing_page(app, env, added, changed, removed) -> list[str]:
    linked = links_the_pdf(app)
    if getattr(env, "pdf_book_linked", None) == linked:
        return []
    env.pdf_book_linked = linked
    return [app.config.root_doc]


def add_pdf_link(app, doctree, docname: str) -> None:
    if docname != app.config.root_doc or not links_the_pdf(app):
        return
    first = next(doctree.findall(nodes.paragraph), None)
    if first is None:
        return
    link = nodes.paragraph(
        "",
        "The whole book is also one PDF, to print or to read offline: ",
        nodes.reference("", PDF_NAME, refuri=PDF_NAME),
        nodes.Text("."),
    )
    first.parent.insert(first.parent.index(first) + 1, link)


def copy_pdf(app, exception) -> None:
    if exception is None and links_the_pdf(app):
        shutil.copy2(Path(app.srcdir) / PDF, Path(app.outdir) / PDF_NAME)


def setup(app):
    app.connect("config-inited", single_page_like_html)
    app.connect("env-get-outdated", reread_landing_page)
    app.connect("doctree-resolved", add_pdf_link)
    app.connect("build-finished", copy_pdf)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
