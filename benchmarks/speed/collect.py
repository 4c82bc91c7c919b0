"""``collect``: arm ERD collection beside raw MuJoCo control steps."""

from __future__ import annotations

import statistics

import mujoco

from benchmarks.speed.harness import median_rate
from mlddpg.config.params import Params
from mlddpg.data import collect
from mlddpg.envs.arm2 import build_model


def section(repeats: int = 5) -> None:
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
        collect.collect(params, "arm2", n, seed=0)

    raw_rates, coll_rates = [], []
    for _ in range(repeats):  # interleaved, so both see the same machine load
        raw_rates += median_rate(raw, n, 1)
        coll_rates += median_rate(full, n, 1)
    r, c = statistics.median(raw_rates), statistics.median(coll_rates)
    print("== collect (arm2, one core) ==")
    print(f"raw MuJoCo mj_step x{cfg.substeps} : {r:10,.0f} control steps/s (median of {repeats})")
    print(f"mlddpg collect      : {c:10,.0f} transitions/s (median of {repeats}; both obs types,"
          f" OU, states, rewards)")
    print(f"ratio collect / raw : {c / r:10.2f}    target >= 10,000 transitions/s:"
          f" {'met' if c >= 10_000 else 'NOT met'}")
