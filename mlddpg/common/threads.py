"""The one thread rule, and the process-wide torch settings every command makes before it computes.

A command's torch threads are its ``--threads`` where given, else its params setting; a
setting of 0 (``train.threads``' default) means the rule: ``RULE_THREADS``. Nothing else decides
a count: the shell's ``OMP_NUM_THREADS`` (or the one Ray sets per task) is ignored, so a stage
computes the same bits under `make repro`, a bare `dvc repro` and `mlddpg sweep`; ``setup_threads``
then writes the count into ``OMP_NUM_THREADS`` for the processes a command starts. The
learning curve's rollouts always run on ``EVALUATION_THREADS`` (in the trainer's process or the
evaluation worker's: the same numbers either way). numpy's BLAS stays on one thread
(``mlddpg/__init__.py``).

Why one thread: a second one gains about 1.2x at K = 10 on a quiet 2-core machine but loses
2.6x when another process takes one of the cores (docs/speed.md).
"""

from __future__ import annotations

import os

RULE_THREADS = 1        # a setting of 0: one thread for any seed count (two are opt-in)
EVALUATION_THREADS = 1  # the learning curve's rollouts, wherever they run


def thread_count(flag: int | None, setting: int) -> int:
    """The torch threads of a command: ``flag`` (its ``--threads``) where given, else
    ``setting`` (its params value); 0 is the rule."""
    n = setting if flag is None else flag
    return n if n > 0 else RULE_THREADS


def setup_threads(threads: int) -> None:
    """A fixed thread count (bit-identical reruns), told to child processes too, and flushed
    denormals: the L2 penalty drives weights subnormal, which slows updates 2-3x on x86 CPUs."""
    import torch

    os.environ["OMP_NUM_THREADS"] = str(threads)
    torch.set_num_threads(threads)
    torch.set_flush_denormal(True)
