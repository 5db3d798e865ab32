"""What the notebooks show besides figures: the package's own source and small tables.

The chapters never paste a second copy of an algorithm into a cell; they call
:func:`show_source` on the function the package runs, so the text and the code cannot
drift apart. IPython is imported when first needed.
"""

from __future__ import annotations

import inspect
from collections.abc import Sequence
from typing import Any

from ._validation import check_int

# The colours of the course's feedback texts (quiz answers, exercise checks): the Okabe–Ito
# green and vermillion of ilcourse.plotting, and a grey, darkened until each keeps WCAG AA's
# contrast of 4.5:1 both on white and as the background of white text, and on the light card
# (#ced6dd) that the book's dark theme puts outputs on.
FEEDBACK_COLORS = {"right": "#00674b", "wrong": "#983f00", "neutral": "#4a4a4a"}


def show_source(obj: Any):
    """The source code of ``obj`` (function, class or module) as a highlighted Markdown code
    block."""
    from IPython.display import Markdown

    module = inspect.getmodule(obj)
    name = (
        f"{module.__name__}.{obj.__qualname__}" if hasattr(obj, "__qualname__") else module.__name__
    )
    return Markdown(f"Source of `{name}`:\n\n```python\n{inspect.getsource(obj).rstrip()}\n```")


def markdown_table(
    rows: Sequence[dict[str, Any]], columns: dict[str, str] | None = None, digits: int = 3
):
    """A list of flat dicts as a Markdown table (floats rounded to ``digits`` significant places).

    Parameters
    ----------
    rows : list of dict
    columns : dict, optional
        Keys to show, mapped to their column titles (default: every key of the first row).
        A row without one of the keys shows a dash there.
    digits : int, optional
        Significant places of a float (at least 1).

    Raises
    ------
    ValueError
        If ``rows`` is empty and no ``columns`` are given, or ``digits`` is below 1.
    TypeError
        If ``digits`` is not an integer.
    """
    from IPython.display import Markdown

    if not rows and columns is None:
        raise ValueError("rows is empty: give at least one row, or the columns of an empty table")
    check_int(digits, "digits")
    columns = columns or {k: k for k in rows[0]}

    def fmt(v: Any) -> str:
        if v is None:
            return "—"
        return f"{v:.{digits}g}" if isinstance(v, float) else str(v)

    lines = ["| " + " | ".join(columns.values()) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(fmt(row.get(k)) for k in columns) + " |" for row in rows]
    return Markdown("\n".join(lines))
