"""``evaluate``: one learning-curve evaluation of the arm, vectorised vs seed by seed."""

from __future__ import annotations

import statistics
import time

import mujoco
import numpy as np

from mlddpg.config.params import Params
from mlddpg.envs.arm2 import build_model


def section(repeats: int = 7) -> None:
    """One learning-curve evaluation of the arm (5 seeds, 1,000 greedy steps each, o_unrelated):
    vectorised (TwoLinkArmBatch) vs seed by seed (SeedBatch), and MuJoCo alone for the floor."""
    import torch

    from mlddpg.common.seeding import torch_generator
    from mlddpg.envs.batch import SeedBatch
    from mlddpg.envs.make import make_builders, make_task
    from mlddpg.evaluate.final import Evaluator
    from mlddpg.learn.nets import Actor, Critic

    torch.set_num_threads(1)
    params, k = Params(), 5
    gens = [torch_generator(s, "bench-eval") for s in range(k)]
    args = (k, 18, 2, 100, gens, True, 0.01)
    actor, critic = Actor(*args).eval(), Critic(*args).eval()
    ev = Evaluator("arm2", params, "unrelated", range(k), np.zeros(2), np.ones(2))
    vec = ev.batch
    loop = SeedBatch([make_task("arm2", params, "eval") for _ in range(k)],
                     [make_builders("arm2", params)["unrelated"] for _ in range(k)])
    model = build_model(params.arm2)
    datas = [mujoco.MjData(model) for _ in range(k)]

    def raw():
        for _ in range(params.arm2.episode_steps):
            for d in datas:
                mujoco.mj_step(model, d, nstep=params.arm2.substeps)

    def rollout(batch):
        ev.batch = batch
        ev.rollout(actor, critic)

    times = {"raw": [], "loop": [], "vec": []}
    for _ in range(repeats):  # interleaved
        for name, fn in (("raw", raw), ("loop", lambda: rollout(loop)), ("vec", lambda: rollout(vec))):
            t = time.perf_counter()
            fn()
            times[name].append(time.perf_counter() - t)
    med = {n: statistics.median(v) for n, v in times.items()}
    print(f"== evaluate (arm2, {k} seeds x {params.arm2.episode_steps} steps, one core) ==")
    print(f"MuJoCo alone (the floor) : {med['raw']:6.3f} s (median of {repeats})")
    print(f"seed by seed (SeedBatch) : {med['loop']:6.3f} s   {med['loop'] / med['raw']:.2f}x the floor")
    print(f"vectorised (arm batch)   : {med['vec']:6.3f} s   {med['vec'] / med['raw']:.2f}x the floor, "
          f"{med['loop'] / med['vec']:.2f}x faster than seed by seed")
    print(f"a 40,000-step run evaluates 400 times: {400 * med['vec']:.0f} s of evaluation per run")
