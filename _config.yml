# Jupyter Book 1 configuration of the course.
title: "Imitation Learning, by running it"
author: "the ilcourse authors"
copyright: "2026"
only_build_toc_files: true
exclude_patterns: [README.md, "_build", ".venv", ".pytest_cache", ".ruff_cache", "**.ipynb_checkpoints", "quizzes", "tests", "benchmarks", "ilcourse", "_ext", "tools", "_static", "binder"]

execute:
  # The book renders the outputs stored in the notebooks, which strict nbval verifies
  # in `make test`; `make notebooks` re-executes them.
  execute_notebooks: "off"
  timeout: 600

parse:
  myst_enable_extensions: [dollarmath, amsmath, colon_fence, deflist]

bibtex_bibfiles:
  - references.bib

# Hosting: set repository.url to your public copy of the course; the launch buttons
# (Binder, Colab, your JupyterHub) and Thebe's live code then open its notebooks.
repository:
  url: https://github.com/your-org/ilcourse
  path_to_book: ""
  branch: main

launch_buttons:
  notebook_interface: jupyterlab
  binderhub_url: https://mybinder.org
  colab_url: https://colab.research.google.com
  jupyterhub_url: ""  # e.g. https://hub.your-university.edu (see README, "Hosting for a class")
  thebe: true

html:
  home_page_in_navbar: true
  use_issues_button: false
  use_repository_button: true

sphinx:
  local_extensions:
    offline_book: _ext
    pdf_book: _ext
  config:
    # No ipywidgets JavaScript from a CDN: the book shows each simulation's static HTML.
    nb_ipywidgets_js: {}
    bibtex_reference_style: author_year
    nb_execution_raise_on_error: true
    nb_render_markdown_format: myst  # Markdown outputs (tables of results) get tables and math
    html_show_copyright: false
    # An explicit colour mode (the theme logs a console error for the empty default);
    # light, because the figures are drawn on white.
    html_context:
      default_mode: light
    # myst-parser checks footnotes before sphinxcontrib-bibtex has created the ones of
    # {footcite}; the citations render correctly (the browser tests check the pages).
    suppress_warnings: ["myst.footnote"]
    myst_footnote_transition: false  # no rule before the footnote bibliography at the end of a page
    # A display that carries both a live widget and an HTML fallback shows the widget in
    # JupyterLab and the (kernel-free) HTML in the book.
    nb_mime_priority_overrides:
      - ["html", "text/html", 0]
      - ["html", "application/vnd.jupyter.widget-view+json", 10]
