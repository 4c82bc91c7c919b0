"""mlddpg: ML-DDPG (Munk, Kober, Babuska, CDC 2016) and its reproduction."""

import os

# numpy's BLAS (OpenBLAS) on one thread unless the user sets it: its threaded reductions change
# the last digits of the report's least-squares fits with the machine's core count, and Ray
# sets OMP_NUM_THREADS per task. torch's threads are set by each command (runtime.py).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

__version__ = "0.1.0"
