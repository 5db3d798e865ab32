"""Input checks shared by the public entry points.

Every check raises :class:`ValueError` (or :class:`TypeError`) with a message that
names the argument and says what was expected, so a learner sees *which* input is
wrong rather than a NaN three functions later.
"""

from __future__ import annotations

import numbers

import numpy as np

ROW_SUM_TOL = 1e-8


def as_finite_array(x, name: str, ndim: tuple[int, ...] | int | None = None) -> np.ndarray:
    """Return ``x`` as a float array, checking its number of dimensions and finiteness."""
    if x is None or isinstance(x, str | bytes):
        raise TypeError(f"{name} must be an array of numbers, got {_describe(x)}")
    try:
        arr = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(
            f"{name} must be an array of numbers (nested lists of equal lengths), got "
            f"{_describe(x)}"
        ) from None
    allowed = (ndim,) if isinstance(ndim, int) else ndim
    if allowed is not None and arr.ndim not in allowed:
        raise ValueError(
            f"{name} must have {' or '.join(map(str, allowed))} dimension(s), got shape {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains NaN or infinite values")
    return arr


def check_distribution_rows(rows: np.ndarray, name: str) -> None:
    """Check that every row of ``rows`` (last axis) is a probability distribution."""
    if np.any(rows < 0):
        raise ValueError(f"{name} has negative probabilities")
    sums = rows.sum(axis=-1)
    bad = np.flatnonzero(np.abs(np.ravel(sums) - 1.0) > ROW_SUM_TOL)
    if bad.size:
        idx = np.unravel_index(bad[0], np.shape(sums))
        raise ValueError(
            f"{name} rows must sum to 1; row {tuple(int(i) for i in idx)} "
            f"sums to {np.ravel(sums)[bad[0]]:.6g}"
        )


def check_index_array(x, name: str, upper: int) -> np.ndarray:
    """Return ``x`` as an int array and check ``0 <= x < upper``."""
    arr = np.asarray(x)
    if arr.size and not np.issubdtype(arr.dtype, np.integer):
        if not np.all(np.equal(np.mod(arr, 1), 0)):
            raise ValueError(f"{name} must hold integers, got dtype {arr.dtype}")
    arr = arr.astype(np.int64)
    if arr.size and (arr.min() < 0 or arr.max() >= upper):
        bad = arr[(arr < 0) | (arr >= upper)][0]
        raise ValueError(f"{name} must lie in [0, {upper}); found {int(bad)}")
    return arr


def check_int(x, name: str, *, minimum: int | None = 1) -> int:
    """Return ``x`` as an ``int``, checking it is an integer (not a bool, float or string) and
    at least ``minimum`` (``None``: any integer)."""
    if isinstance(x, np.ndarray) and x.ndim == 0:
        x = x.item()
    if isinstance(x, bool) or not isinstance(x, numbers.Integral):
        raise TypeError(f"{name} must be an integer, got {_describe(x)}")
    if minimum is not None and x < minimum:
        kind = {0: "a non-negative integer", 1: "a positive integer"}.get(
            minimum, f"an integer >= {minimum}"
        )
        raise ValueError(f"{name} must be {kind}, got {int(x)}")
    return int(x)


def check_optional_int(x, name: str, *, minimum: int | None = 1) -> int | None:
    """:func:`check_int`, with ``None`` allowed (and returned)."""
    return None if x is None else check_int(x, name, minimum=minimum)


def check_real(
    x,
    name: str,
    *,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
    high_open: bool = False,
) -> float:
    """Return ``x`` as a finite ``float`` in the interval from ``low`` to ``high``.

    The interval is closed unless ``low_open``/``high_open``; ``None`` leaves a side unbounded.
    A string, a bool or an array is a :class:`TypeError`; NaN, infinity or a value outside the
    interval a :class:`ValueError` naming the interval.
    """
    if isinstance(x, np.ndarray) and x.ndim == 0:
        x = x.item()
    if isinstance(x, bool) or not isinstance(x, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {_describe(x)}")
    value = float(x)
    if not np.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    below = low is not None and (value <= low if low_open else value < low)
    above = high is not None and (value >= high if high_open else value > high)
    if (below or above) and high is None and low == 0:
        raise ValueError(
            f"{name} must be {'positive' if low_open else 'non-negative'}, got {value:g}"
        )
    if below or above:
        left = "(" if low_open or low is None else "["
        right = ")" if high_open or high is None else "]"
        lo = "-inf" if low is None else f"{low:g}"
        hi = "inf" if high is None else f"{high:g}"
        raise ValueError(f"{name} must lie in {left}{lo}, {hi}{right}, got {value:g}")
    return value


def check_optional_real(x, name: str, **bounds) -> float | None:
    """:func:`check_real`, with ``None`` allowed (and returned)."""
    return None if x is None else check_real(x, name, **bounds)


def check_probability(x, name: str) -> float:
    """Return ``x`` as a float in [0, 1]."""
    return check_real(x, name, low=0.0, high=1.0)


def check_discount(x, name: str = "gamma", *, allow_one: bool = True) -> float:
    """Return a discount factor, in (0, 1] (or (0, 1) when ``allow_one`` is False)."""
    return check_real(x, name, low=0.0, high=1.0, low_open=True, high_open=not allow_one)


def check_choice(x, name: str, options) -> str:
    """Return ``x`` after checking it is one of ``options``."""
    options = tuple(options)
    if x not in options:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, options))}; got {x!r}")
    return x


def check_instance(x, kind: type, name: str, *, optional: bool = False):
    """Return ``x`` after checking it is a ``kind`` (or None, when ``optional``)."""
    if not (isinstance(x, kind) or (optional and x is None)):
        article = "an" if kind.__name__[0] in "AEIOU" else "a"
        raise TypeError(f"{name} must be {article} {kind.__name__}, got {type(x).__name__}")
    return x


def check_callable(fn, name: str):
    """Return ``fn`` after checking it can be called."""
    if not callable(fn):
        raise TypeError(f"{name} must be callable, got {_describe(fn)}")
    return fn


def check_same_length(name_a: str, a, name_b: str, b) -> int:
    """Check that ``a`` and ``b`` have the same length and return it."""
    if len(a) != len(b):
        raise ValueError(
            f"{name_a} and {name_b} must have the same length, got {len(a)} and {len(b)}"
        )
    return len(a)


def check_nonempty(x, name: str, what: str = "element"):
    """Return ``x`` after checking it has at least one element (``len(x) > 0``)."""
    if len(x) == 0:
        raise ValueError(f"{name} is empty: at least one {what} is needed")
    return x


def check_finite_loss(value, who: str, step: int) -> float:
    """Return a training loss, or stop training with an error naming ``who`` and the ``step``
    when the loss is NaN or infinite (so no diverged model is returned as if trained)."""
    value = float(value)
    if not np.isfinite(value):
        raise FloatingPointError(
            f"{who}: the training loss became {value} at step {step}; the model diverged "
            "(check the data for extreme values, or lower the learning rate)"
        )
    return value


def _describe(x) -> str:
    """A short description of a bad value: its type, and the value where short."""
    text = repr(x)
    return type(x).__name__ + (f" {text}" if len(text) <= 40 else "")
