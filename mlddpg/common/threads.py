"""Process-wide torch settings every stage makes before it computes."""

from __future__ import annotations

import torch


def setup_threads(threads: int) -> None:
    """A fixed thread count (bit-identical reruns) and flushed denormals: the L2 penalty drives
    weights subnormal, which slows updates 2-3x on x86 CPUs."""
    torch.set_num_threads(threads)
    torch.set_flush_denormal(True)
