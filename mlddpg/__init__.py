"""mlddpg: ML-DDPG (Munk, Kober, Babuska, CDC 2016) and its reproduction."""

import os

# numpy's BLAS (OpenBLAS) on one thread unless the user sets it: its threaded reductions change
# the last digits of the report's least-squares fits with the machine's core count, and Ray
# sets OMP_NUM_THREADS per task. torch's threads are set by each command (common/threads.py).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

__version__ = "0.1.0"


def _die_with_parent() -> None:
    """A stage that `mlddpg sweep` runs (MLDDPG_PARENT_PID set) dies with the process that
    started it (Linux PR_SET_PDEATHSIG), and so does any process it starts in turn: a killed
    Ray worker leaves nothing running."""
    import ctypes
    import signal

    try:
        ctypes.CDLL(None).prctl(1, signal.SIGKILL)
    except (OSError, AttributeError):  # not Linux: the stage may outlive a killed worker
        return
    if os.getppid() == 1:  # the parent died before the line above
        os._exit(1)


if os.environ.get("MLDDPG_PARENT_PID"):
    _die_with_parent()
