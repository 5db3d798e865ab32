"""The one PyTorch helper the learners share (imported only by the modules that use torch)."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import torch


@contextmanager
def torch_threads(n: int) -> Iterator[None]:
    """Run the block (or the decorated function) with ``n`` torch threads, then restore the setting; one is fastest for small networks."""
    previous = torch.get_num_threads()
    torch.set_num_threads(n)
    try:
        yield
    finally:
        torch.set_num_threads(previous)
