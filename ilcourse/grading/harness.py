"""The grader's side inside a submission's kernel: call the learner's function, send back
what it returned.

The grader (:mod:`ilcourse.grading.grader`) executes this file's source in the kernel of
the executed submission, in a fresh namespace, and calls :func:`run_exercise`. The cases
arrive as a pickle the grader wrote (the kernel trusts the grader, never the reverse); the
results go back as JSON (:func:`encode`), which the grader reads with :func:`decode` and
scores in its own process: nothing the kernel sends is ever unpickled or executed there.

While the learner's function runs, a profiler watches for the code of the package's own
solution (identified by file, first line and name, so that rebinding a module attribute
does not hide it): a call that ran it is marked ``used_reference``.
"""

from __future__ import annotations

import json
import math
import pickle
import sys
import threading
from typing import Any

# The largest result file the grader reads (a learner's function could return anything).
MAX_RESULT_BYTES = 64 * 2**20


def run_exercise(
    namespace: dict,
    function: str,
    cases_path: str,
    results_path: str,
    watched: list[list],
    timeout: float,
) -> None:
    """Call ``namespace[function]`` on every case in ``cases_path`` and write the outcomes to
    ``results_path`` as JSON: ``{"missing": true}`` when the notebook defines no such
    function, else ``{"outcomes": [...]}``, each with ``kind``, ``value``, ``error`` and
    ``used_reference`` (the fields of :class:`ilcourse.exercises.core.Outcome`)."""
    from ilcourse.exercises.core import run_case

    fn = namespace.get(function)
    if not callable(fn):
        _write(results_path, {"missing": True})
        return
    with open(cases_path, "rb") as f:
        cases = pickle.load(f)
    codes = {tuple(w) for w in watched}
    outcomes = []
    for i, kwargs in enumerate(cases):
        hit = [False]

        def profile(frame, event, arg, hit=hit):
            code = frame.f_code
            if event == "call" and (code.co_filename, code.co_firstlineno, code.co_name) in codes:
                hit[0] = True

        sys.setprofile(profile)
        threading.setprofile(profile)
        try:
            outcome = run_case(fn, kwargs, timeout)
        finally:
            sys.setprofile(None)
            threading.setprofile(None)
        outcomes.append(
            {
                "kind": outcome.kind,
                "value": _encode_or_name(outcome.value),
                "error": outcome.error[:2000],
                "used_reference": hit[0],
            }
        )
        if i == 0 and (
            outcome.kind == "not implemented"
            or (outcome.kind == "returned" and outcome.value is None)
        ):
            break  # not attempted: the rest would say nothing more
    _write(results_path, {"outcomes": outcomes})


def _write(path: str, data: dict) -> None:
    with open(path, "w") as f:
        json.dump(data, f, allow_nan=True)


def _encode_or_name(value: Any) -> Any:
    """:func:`encode`, or ``{"__unreadable__": type}`` for a value it cannot take apart."""
    try:
        return encode(value)
    except Exception:  # a learner's result may be anything at all
        return {"__unreadable__": type(value).__name__}


def encode(value: Any) -> Any:
    """``value`` as JSON data: None, booleans, integers, finite floats (``np.float64``
    included, a float) and strings as themselves, lists item by item; non-finite floats as
    ``{"__float__": "nan"}`` (and the like); numpy arrays and the other numpy scalars, and
    torch tensors, as ``{"__array__": nested lists, "dtype": ..., "shape": ...}`` when their
    dtype is boolean, integer or real; tuples as ``{"__tuple__": [...]}``; string-keyed dicts
    as ``{"__dict__": {...}}``; anything else (complex or string arrays included) as
    ``{"__unreadable__": type}``, and the case fails."""
    if value is None or isinstance(value, bool | int | str):
        return value
    if isinstance(value, float):
        return float(value) if math.isfinite(value) else {"__float__": repr(value)}
    torch = sys.modules.get("torch")
    if torch is not None and isinstance(value, torch.Tensor):
        value = value.detach().cpu()  # (float64 keeps every digit; bfloat16 has no numpy twin)
        value = (value.double() if value.is_floating_point() else value).numpy()
    if hasattr(value, "__array__") and hasattr(value, "dtype") and hasattr(value, "tolist"):
        if value.dtype.kind not in "biuf":
            return {"__unreadable__": f"array of dtype {value.dtype}"}
        return {
            "__array__": _finite_lists(value.tolist()),
            "dtype": str(value.dtype),
            "shape": list(value.shape),
        }
    if isinstance(value, tuple):
        return {"__tuple__": [encode(v) for v in value]}
    if isinstance(value, list):
        return [encode(v) for v in value]
    if isinstance(value, dict) and all(isinstance(k, str) for k in value):
        return {"__dict__": {k: encode(v) for k, v in value.items()}}
    return {"__unreadable__": type(value).__name__}


def _finite_lists(data: Any) -> Any:
    if isinstance(data, list):
        return [_finite_lists(v) for v in data]
    if isinstance(data, float) and not math.isfinite(data):
        return {"__float__": repr(data)}
    return data


class Unreadable:
    """A result the grader could not read back (its type is kept for the hint)."""

    def __init__(self, kind: str) -> None:
        self.kind = kind

    def __repr__(self) -> str:
        return f"<unreadable {self.kind}>"


def decode(data: Any) -> Any:
    """The inverse of :func:`encode` (arrays come back as numpy arrays of their dtype)."""
    import numpy as np

    if isinstance(data, list):
        return [decode(v) for v in data]
    if not isinstance(data, dict):
        return data
    if "__float__" in data:
        return float(data["__float__"])
    if "__array__" in data:
        dtype = np.dtype(str(data["dtype"]))
        if dtype.kind not in "biuf":
            return Unreadable(f"array of dtype {dtype}")
        return np.array(_floats(data["__array__"]), dtype=dtype).reshape(data["shape"])
    if "__tuple__" in data:
        return tuple(decode(v) for v in data["__tuple__"])
    if "__dict__" in data:
        return {k: decode(v) for k, v in data["__dict__"].items()}
    return Unreadable(str(data.get("__unreadable__", "value")))


def _floats(data: Any) -> Any:
    if isinstance(data, list):
        return [_floats(v) for v in data]
    if isinstance(data, dict):
        return float(data["__float__"])
    return data
