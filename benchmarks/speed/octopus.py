"""``octopus``: octopus ERD collection beside MuJoCo alone, and the passive-force callback."""

from __future__ import annotations

import statistics

import mujoco
import numpy as np

from benchmarks.speed.harness import median_rate
from mlddpg.config.params import Params
from mlddpg.data import collect


def section(repeats: int = 5) -> None:
    """Octopus ERD collection vs MuJoCo alone (RK4, 25 sub-steps, no extra forces), and the cost
    of one call of the compiled passive-force callback (pressure, drag, gravity)."""
    from mlddpg.envs import octopus

    params = Params()
    plant = octopus.OctopusPlant(params.octopus)
    m, d = plant.model, plant.data
    n_actions, n_calls = 500, 20_000
    u = np.full(36, 0.5)

    def raw():
        plant.reset()
        d.ctrl[:] = u
        for _ in range(n_actions):
            mujoco.mj_step(m, d, nstep=octopus.SUBSTEPS)

    def with_forces():
        plant.reset()
        for _ in range(n_actions):
            plant.step(u)

    def callback():
        for _ in range(n_calls):
            octopus._callback(m, d)

    def collection():
        collect.collect(params, "octopus", n_actions, seed=0)

    callback()  # compile / load the numba cache outside the timing
    rates = {k: [] for k in ("raw", "forces", "callback", "collect")}
    for _ in range(repeats):
        rates["raw"] += median_rate(raw, n_actions, 1)
        rates["forces"] += median_rate(with_forces, n_actions, 1)
        rates["callback"] += median_rate(callback, n_calls, 1)
        rates["collect"] += median_rate(collection, n_actions, 1)
    med = {k: statistics.median(v) for k, v in rates.items()}
    print("== octopus (one core) ==")
    print(f"MuJoCo alone, RK4 x{octopus.SUBSTEPS}   : {med['raw']:10,.0f} actions/s (median of {repeats})")
    print(f"plus pressure/drag/gravity : {med['forces']:10,.0f} actions/s "
          f"({med['forces'] / med['raw']:.2f} of MuJoCo alone; 100 callbacks per action)")
    print(f"one passive callback       : {1e6 / med['callback']:10.2f} us")
    print(f"mlddpg collect --env octopus: {med['collect']:9,.0f} transitions/s (both obs types, OU, "
          f"touch test)    target >= 500: {'met' if med['collect'] >= 500 else 'NOT met'}")
