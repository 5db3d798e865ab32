"""The course's self-check quizzes, one YAML file per chapter (format: :mod:`ilcourse.quiz`).

The package installs this folder as ``ilcourse._quizzes`` (pyproject.toml), so that a wheel
holds the files and an editable install finds them here.
"""
