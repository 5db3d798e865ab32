# The course's commands. Every target creates .venv and installs the locked environment
# (requirements.txt) plus ilcourse (editable) the first time, then reuses it.
#   make book       build the HTML book from the notebooks' stored outputs
#   make pdf        the whole book as one PDF (_build/pdf/ilcourse.pdf), then make book to link it
#   make test       lint, unit tests, strict nbval over every chapter, strict book build
#   make notebooks  re-execute every chapter in place (outputs and widget state stored)
#   make lab        open JupyterLab on the course with the course's kernel
#   make bench      run the benchmarks; their tables land in benchmarks/results/ (the book's appendix)

PYTHON ?= python3
VENV   := .venv
BIN    := $(CURDIR)/$(VENV)/bin
STAMP  := $(VENV)/.installed
# Put the venv first on PATH so that Jupyter's "python3" kernel is the course's Python.
export PATH := $(BIN):$(PATH)
export PYDEVD_DISABLE_FILE_VALIDATION := 1

NOTEBOOKS := $(wildcard chapters/*.ipynb)

.PHONY: book pdf test notebooks lab bench lock clean

$(STAMP): requirements.txt pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade "pip>=24" "setuptools>=77"
	$(BIN)/python -m pip install --quiet -r requirements.txt
	$(BIN)/python -m pip install --quiet --no-deps --no-build-isolation -e .
	touch $@

book: $(STAMP)
	tools/fetch_assets.sh
	$(BIN)/jupyter-book build . --quiet
	@echo "Book: $(CURDIR)/_build/html/index.html"

# The single-page build printed by the system's headless Chromium (tools/build_pdf.py), then
# the HTML book, which copies the PDF and links it from its landing page (_ext/pdf_book.py).
pdf: $(STAMP)
	tools/fetch_assets.sh
	$(BIN)/jupyter-book build . --builder singlehtml --quiet
	$(BIN)/python -m tools.build_pdf _build/singlehtml _build/pdf/ilcourse.pdf
	$(MAKE) book

test: $(STAMP)
	$(BIN)/ruff check .
	tools/fetch_assets.sh
	rm -rf _build
	$(BIN)/jupyter-book build . -W -n --keep-going --quiet
	$(BIN)/python tools/page_weights.py _build/html --limit-mb 5
	tools/ensure_tools.sh
	$(BIN)/python -m pytest tests chapters --nbval --nbval-current-env --nbval-cell-timeout=600 -p no:cacheprovider

notebooks: $(STAMP)
	$(BIN)/jupyter nbconvert --to notebook --execute --inplace \
	  --ExecutePreprocessor.timeout=600 --ExecutePreprocessor.store_widget_state=True $(NOTEBOOKS)

# Root (containers, some classroom servers) must say so explicitly to Jupyter.
ROOT_FLAG := $(if $(filter 0,$(shell id -u)),--allow-root)

lab: $(STAMP)
	$(BIN)/jupyter lab $(ROOT_FLAG) --notebook-dir=$(CURDIR) chapters/

# Every benchmark runs (each writes benchmarks/results/NAME.md for the appendix); the target
# fails at the end if any missed its threshold.
BENCHMARKS := notebook_times bc_tabular sim_latency irl_passes gail_cartpole chunk_sampling
bench: $(STAMP)
	@status=0; for b in $(BENCHMARKS); do echo "== $$b"; $(BIN)/python benchmarks/$$b.py || status=1; done; exit $$status

# Re-resolve the lock from requirements.in (needs the package index).
lock:
	rm -rf .lockenv && $(PYTHON) -m venv .lockenv
	.lockenv/bin/pip install --quiet -r requirements.in
	{ sed -n '1,3p' requirements.txt; .lockenv/bin/pip freeze | sed 's/^torch==\(.*\)+cpu/torch==\1/'; } > requirements.lock.tmp
	mv requirements.lock.tmp requirements.txt && rm -rf .lockenv

clean:
	rm -rf _build
