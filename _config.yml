# Jupyter Book 1 configuration of the course.
title: "Imitation Learning, by running it"
author: "the ilcourse authors"
copyright: "2026"
only_build_toc_files: true
exclude_patterns: [README.md, "_build", ".venv", ".pytest_cache", ".ruff_cache", "**.ipynb_checkpoints", "quizzes", "tests", "benchmarks", "ilcourse"]

execute:
  # The book renders the outputs stored in the notebooks, which strict nbval verifies
  # in `make test`; `make notebooks` re-executes them.
  execute_notebooks: "off"
  timeout: 600

parse:
  myst_enable_extensions: [dollarmath, amsmath, colon_fence, deflist]

bibtex_bibfiles:
  - references.bib

html:
  home_page_in_navbar: true
  use_issues_button: false
  use_repository_button: false

sphinx:
  config:
    bibtex_reference_style: author_year
    nb_execution_raise_on_error: true
    nb_render_markdown_format: myst  # Markdown outputs (tables of results) get tables and math
    html_show_copyright: false
    # myst-parser checks footnotes before sphinxcontrib-bibtex has created the ones of
    # {footcite}; the citations render correctly (the browser tests check the pages).
    suppress_warnings: ["myst.footnote"]
    myst_footnote_transition: false  # no rule before the footnote bibliography at the end of a page
    # A display that carries both a live widget and an HTML fallback shows the widget in
    # JupyterLab and the (kernel-free) HTML in the book.
    nb_mime_priority_overrides:
      - ["html", "text/html", 0]
      - ["html", "application/vnd.jupyter.widget-view+json", 10]
