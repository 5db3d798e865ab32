"""Build helpers of the course (run from the repository's root: ``python -m tools.build_pdf``)."""
