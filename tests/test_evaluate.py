"""The evaluation rollouts: the vectorised arm batch, the fast policy and the curve evaluator."""

import numpy as np
import pytest
import torch

from mlddpg.config import Params
from mlddpg.envs import make_batch, make_builders, make_task
from mlddpg.envs.arm2 import TwoLinkArmBatch
from mlddpg.envs.batch import SeedBatch
from mlddpg.evaluate import CurveEvaluator, Evaluator
from mlddpg.nets import Actor, Critic
from mlddpg.seeding import numpy_rng, torch_generator

P = Params()


def _nets(k, obs_dim, batch_norm=True, seed=0):
    gens = [torch_generator(seed + i, "test-eval") for i in range(k)]
    args = (k, obs_dim, 2, 100, gens, batch_norm, 0.01)
    actor, critic = Actor(*args), Critic(*args)
    if batch_norm:  # running statistics away from (0, 1), so folding them in is really tested
        with torch.no_grad():
            for m in (actor, critic):
                m.state.norm.running_mean.uniform_(-1, 1, generator=gens[0])
                m.state.norm.running_var.uniform_(0.2, 3, generator=gens[0])
    return actor.eval(), critic.eval()


@pytest.mark.parametrize("obs_type", ["unrelated", "redundant", "state"])
def test_arm_batch_equals_seed_by_seed(obs_type):
    """The vectorised arm batch gives every row exactly what the per-episode task gives."""
    k = 3
    vec = make_batch("arm2", P, obs_type, k)
    assert isinstance(vec, TwoLinkArmBatch)
    loop = SeedBatch([make_task("arm2", P, "eval") for _ in range(k)],
                     [make_builders("arm2", P)[obs_type] for _ in range(k)])
    rng = np.random.default_rng(5)
    a = vec.reset([numpy_rng(s, "eval-noise") for s in range(k)])
    b = loop.reset([numpy_rng(s, "eval-noise") for s in range(k)])
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)
    rows, steps = np.arange(k), 0
    while True:
        u = rng.uniform(-1, 1, (k, 2))
        a, b = vec.step(u, rows), loop.step(u, rows)
        for x, y in zip(a, b):
            np.testing.assert_array_equal(x, y)
        steps += 1
        if a[5].all():
            break
    assert steps == P.arm2.episode_steps  # 1,000 steps, 6 reference changes on the way
    assert len(np.unique(a[3][:, 4:6], axis=0)) == 1  # the evaluation reference: shared


@pytest.mark.parametrize("batch_norm", [True, False])
def test_greedy_policy_equals_module(batch_norm):
    actor, _ = _nets(4, 24, batch_norm)
    o = torch.randn(4, 1, 24, generator=torch_generator(1, "o")) * 3
    with torch.no_grad():
        ref = actor(o)
    fast = actor.greedy()(o)
    assert fast.shape == (4, 1, 2)
    torch.testing.assert_close(fast, ref, rtol=1e-5, atol=1e-6)


def test_rollout_is_reproducible_with_per_seed_noise():
    actor, critic = _nets(2, 18)
    ev = Evaluator("arm2", P, "unrelated", [0, 1], np.zeros(2), np.ones(2))
    r1, r2 = ev.rollout(actor, critic), ev.rollout(actor, critic)
    np.testing.assert_array_equal(r1.reward, r2.reward)
    np.testing.assert_array_equal(r1.obs, r2.obs)
    assert r1.valid.all() and r1.state.shape == (2, 1001, 6)
    # o_unrelated's noise restarts at every evaluation, and differs between seeds
    assert not np.array_equal(r1.obs[0, :, 4:16], r1.obs[1, :, 4:16])


def test_curve_evaluator_shares_the_work_and_keeps_step_order():
    """With a worker, the trainer evaluates the snapshots the busy worker cannot take; the curve
    is identical to the all-inline one and comes back in step order."""
    seeds = [0, 1]
    snaps = []
    for i in range(6):
        snaps.append(_nets(2, 18, seed=10 * i))
    inline = CurveEvaluator("arm2", P, "unrelated", seeds, np.zeros(2), np.ones(2), 0.99, 5.0)
    for i, (a, c) in enumerate(snaps):
        inline.submit(100 * (i + 1), a, c)
    want = inline.results(wait=True)
    inline.close()

    shared = CurveEvaluator("arm2", P, "unrelated", seeds, np.zeros(2), np.ones(2), 0.99, 5.0,
                            workers=1)
    try:
        got = []
        for i, (a, c) in enumerate(snaps):
            shared.submit(100 * (i + 1), a, c)
            got += shared.results()
        got += shared.results(wait=True)
    finally:
        shared.close()
    assert [s for s, _ in got] == [100, 200, 300, 400, 500, 600]
    # the worker (still starting up) took the first two; the trainer the rest, mostly
    assert 1 <= shared.here <= 4, shared.here
    for (s1, v1), (s2, v2) in zip(want, got):
        assert s1 == s2
        np.testing.assert_array_equal(v1, v2)


def test_a_failing_evaluation_in_the_worker_is_raised_in_the_trainer():
    """The worker's SimulationError comes back as itself (a diverged policy must fail loudly)."""
    from mlddpg.errors import SimulationError

    actor, critic = _nets(1, 18)
    with torch.no_grad():
        actor.out.bias.fill_(float("nan"))  # NaN controls: MuJoCo's BADCTRL warning
    ev = CurveEvaluator("arm2", P, "unrelated", [0], np.zeros(2), np.ones(2), 0.99, 5.0, workers=1)
    try:
        ev.submit(100, actor, critic)
        assert ev.sent == 1 and ev.here == 0
        with pytest.raises(SimulationError, match="unstable"):
            ev.results(wait=True)
    finally:
        ev.close()
