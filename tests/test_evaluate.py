"""The evaluation rollouts: the vectorised arm batch, the fast policy and the curve evaluator."""

import numpy as np
import pytest
import torch

from mlddpg.common.seeding import numpy_rng, torch_generator
from mlddpg.config.params import Params
from mlddpg.envs.arm2 import TwoLinkArmBatch
from mlddpg.envs.batch import SeedBatch
from mlddpg.envs.make import make_batch, make_builders, make_task
from mlddpg.evaluate.during_training import CurveEvaluator
from mlddpg.evaluate.rollout import Evaluator, Rollout
from mlddpg.learn.nets import Actor, Critic
from mlddpg.runs.curve import CURVE_COLUMNS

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


def test_limit_share_counts_the_commands_the_plant_clips():
    """Seed 0's actor outputs a constant 3 (scaled), seed 1's 0.5. Unscaled with the data's
    std 0.2 that is 0.6 and 0.1 (inside [-1, 1]); with std 0.5 seed 0 commands
    1.5 on both motors (clipped at every step) and seed 1 0.25 (never)."""
    actor, critic = _nets(2, 18)
    with torch.no_grad():
        actor.out.weight.zero_()
        actor.out.bias[0].fill_(3.0)
        actor.out.bias[1].fill_(0.5)
    for std, want in ((0.2, [0.0, 0.0]), (0.5, [1.0, 0.0])):
        roll = Evaluator("arm2", P, "unrelated", [0, 1], np.zeros(2), np.full(2, std)).rollout(
            actor, critic)
        np.testing.assert_array_equal(roll.summary(0.99, 5.0)[:, 5], want)
        assert np.abs(roll.control).max() <= 1.0
    np.testing.assert_array_equal(roll.summary(0.99, 2.0)[:, 1], [1.0, 0.0])  # |3| > 2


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
    # every snapshot was evaluated exactly once, by one side or the other; the idle worker
    # takes the first `depth` (nothing waits on it yet), and while it is still starting up
    # (seconds: a spawned process importing torch and MuJoCo) the trainer takes the next ones
    assert shared.here + shared.sent == len(snaps), (shared.here, shared.sent)
    assert shared.sent >= CurveEvaluator.depth >= 1, shared.sent
    assert shared.here >= 1, shared.here
    assert not shared.waiting
    for (s1, v1), (s2, v2) in zip(want, got):
        assert s1 == s2
        np.testing.assert_array_equal(v1, v2)


def test_a_failing_evaluation_in_the_worker_is_raised_in_the_trainer():
    """The worker's SimulationError comes back as itself (a diverged policy must fail loudly)."""
    from mlddpg.common.errors import SimulationError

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


def _hand_rollout() -> Rollout:
    """K = 2 seeds, T = 4 steps. Seed 0 terminates after 3 steps (its step 4 is padding, filled
    with junk that must not count); seed 1 runs into the time limit and is bootstrapped with
    q_end = 8 (zero for the terminated seed, as Evaluator.rollout leaves it)."""
    reward = np.array([[1.0, 2.0, 4.0, 99.0], [-1.0, -2.0, 0.0, 2.0]])
    valid = np.array([[True, True, True, False], [True, True, True, True]])
    # bound 1: |a| > 1 counts, |a| = 1 does not
    action = np.array([[[0.5, 2.0], [-3.0, 0.1], [1.0, -1.0], [50.0, 50.0]],
                       [[0.0, 0.0], [0.0, 0.0], [1.5, 0.0], [0.0, -1.01]]])
    distance = np.array([[0.3, 0.2, 0.1, 9.0], [0.5, 0.4, 0.3, 0.25]])
    q = np.array([[1.0, 2.0, 3.0, 100.0], [4.0, 4.0, 5.0, 7.0]])
    k, t = reward.shape
    return Rollout(obs=np.zeros((k, t, 3), np.float32), action=action.astype(np.float32),
                   control=action.clip(-1, 1), reward=reward, state=np.zeros((k, t + 1, 6)),
                   distance=distance, valid=valid, q=q, terminated=np.array([True, False]),
                   q_end=np.array([0.0, 8.0]), clipped=np.abs(action) > 1)


def test_rollout_summary_by_hand():
    """Every column of Rollout.summary on hand numbers, gamma = 0.5, bound = 1."""
    import dataclasses

    roll = _hand_rollout()
    assert list(CURVE_COLUMNS) == ["return", "saturation_share", "final_distance", "mean_q",
                                   "discounted_return", "limit_share", "terminated_share"]
    np.testing.assert_array_equal(roll.lengths(), [3, 4])
    # seed 0, return-to-go (terminated: nothing after the last reward):
    #   t=2: 4, t=1: 2 + 0.5 * 4 = 4, t=0: 1 + 0.5 * 4 = 3          -> mean 11/3
    # seed 1, bootstrapped with q_end = 8:
    #   t=3: 2 + 0.5 * 8 = 6, t=2: 0 + 3 = 3, t=1: -2 + 1.5 = -0.5, t=0: -1 - 0.25 = -1.25
    #                                                               -> mean 7.25 / 4
    # limit_share: here the actuator's limits are the bound (clipped = |a| > 1); seed 0's
    # episode terminated, seed 1's was cut by the time limit
    want = np.array([[7.0, 2 / 6, 0.1, 2.0, 11 / 3, 2 / 6, 1.0],
                     [-1.0, 2 / 8, 0.25, 5.0, 7.25 / 4, 2 / 8, 0.0]])
    np.testing.assert_allclose(roll.summary(0.5, 1.0), want, rtol=1e-12)
    # without q_end the time-limit cut is not bootstrapped: 2, 1, -1.5, -1.75 -> mean -0.0625
    got = dataclasses.replace(roll, q_end=None).summary(0.5, 1.0)
    np.testing.assert_allclose(got[:, 4], [11 / 3, -0.0625], rtol=1e-12)
    np.testing.assert_allclose(got[:, :4], want[:, :4], rtol=1e-12)
    # a rollout that did not record the clip has no limit share
    assert np.isnan(dataclasses.replace(roll, clipped=None).summary(0.5, 1.0)[:, 5]).all()
    # gamma = 0: the return-to-go is the reward itself (and q_end drops out)
    np.testing.assert_allclose(roll.summary(0.0, 1.0)[:, 4], [7 / 3, -1 / 4], rtol=1e-12)


def test_rollout_summary_after_a_warmup():
    """With a warm-up of 1 step every column covers the policy's steps only, while the
    return-to-go of those steps still sums the whole rest of the episode; an episode that ends
    inside the warm-up has no numbers."""
    import dataclasses

    roll = dataclasses.replace(_hand_rollout(), warmup=1)
    # seed 0: return 2 + 4, actions (-3, 0.1), (1, -1): 1 of 4 saturated, Q mean (2 + 3) / 2,
    #   return-to-go mean (4 + 4) / 2; seed 1: 0, 2 of 6, Q 16 / 3, (-0.5 + 3 + 6) / 3
    want = np.array([[6.0, 1 / 4, 0.1, 2.5, 4.0, 1 / 4, 1.0],
                     [0.0, 2 / 6, 0.25, 16 / 3, 8.5 / 3, 2 / 6, 0.0]])
    np.testing.assert_allclose(roll.summary(0.5, 1.0), want, rtol=1e-12)
    ended = dataclasses.replace(roll, warmup=3).summary(0.5, 1.0)
    assert np.isnan(ended[0]).all()
    np.testing.assert_allclose(ended[1], [2.0, 1 / 2, 0.25, 7.0, 6.0, 1 / 2, 0.0], rtol=1e-12)
