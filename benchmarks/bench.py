"""mlddpg benchmarks: prints each figure beside what it is compared against.

    .venv/bin/python benchmarks/bench.py            # everything
    .venv/bin/python benchmarks/bench.py collect    # one section

Figures are medians of interleaved repeats measured in this one run, on one core.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import mujoco
import numpy as np

from mlddpg import erd
from mlddpg.config import Params
from mlddpg.envs.arm2 import build_model


def _median_rate(fn, n_items: int, repeats: int) -> list[float]:
    rates = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        rates.append(n_items / (time.perf_counter() - t))
    return rates


def bench_collect(repeats: int = 5) -> None:
    """Arm ERD collection (both observation types, OU policy) vs raw MuJoCo control steps."""
    params = Params()
    cfg = params.arm2
    model = build_model(cfg)
    data = mujoco.MjData(model)
    n = 10_000

    def raw():
        for _ in range(n):
            mujoco.mj_step(model, data, nstep=cfg.substeps)

    def full():
        erd.collect(params, "arm2", n, seed=0)

    raw_rates, coll_rates = [], []
    for _ in range(repeats):  # interleaved, so both see the same machine load
        raw_rates += _median_rate(raw, n, 1)
        coll_rates += _median_rate(full, n, 1)
    r, c = statistics.median(raw_rates), statistics.median(coll_rates)
    print("== collect (arm2, one core) ==")
    print(f"raw MuJoCo mj_step x{cfg.substeps} : {r:10,.0f} control steps/s (median of {repeats})")
    print(f"mlddpg collect      : {c:10,.0f} transitions/s (median of {repeats}; both obs types,"
          f" OU, states, rewards)")
    print(f"ratio collect / raw : {c / r:10.2f}    target >= 10,000 transitions/s:"
          f" {'met' if c >= 10_000 else 'NOT met'}")


SECTIONS = {"collect": bench_collect}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("sections", nargs="*", choices=[[], *SECTIONS], default=[])
    args = ap.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    for name in args.sections or SECTIONS:
        SECTIONS[name]()


if __name__ == "__main__":
    np.seterr(all="raise")
    main()
