"""Fitted Q evaluation (mlddpg/evaluate/fqe.py) on a chain whose Q^pi has a closed form, and
its estimate over the data's episode starts (never window starts)."""

import numpy as np
import pytest
import torch

from mlddpg.config.params import FQEConfig
from mlddpg.data.replay import Transitions
from mlddpg.evaluate import fqe
from mlddpg.learn.engine import Engine
from mlddpg.learn.nets import Actor

L, GAMMA = 5, 0.9  # a chain of 5 steps: s -> s + 1 whatever the action, r = -a^2, terminal at the end


def _chain(episodes: int, seed: int = 0) -> tuple[Transitions, np.ndarray]:
    rng = np.random.default_rng(seed)
    s = np.tile(np.arange(L), episodes)
    a = rng.uniform(-1.5, 1.5, (len(s), 1)).astype(np.float32)
    eye = np.eye(L + 1, dtype=np.float32)
    t = torch.as_tensor
    tr = Transitions(t(eye[s]), t(a), t(-(a[:, 0] ** 2)), t(eye[s + 1]),
                     t((s == L - 1).astype(np.float32)), np.zeros(1), np.ones(1))
    return tr, np.repeat(np.arange(episodes), L)


def _constant(c: float, k: int) -> Actor:
    actor = Actor(k, L + 1, 1, 8, [torch.Generator().manual_seed(i) for i in range(k)], False, 0.01)
    with torch.no_grad():
        actor.out.weight.zero_()
        actor.out.bias.fill_(c)
    return actor


def test_episode_starts_are_each_episode_s_first_step():
    assert fqe.episode_starts(np.array([0, 0, 0, 1, 1, 2, 3, 3])).tolist() == [0, 3, 5, 6]
    assert fqe.episode_starts(np.array([], dtype=int)).tolist() == []


@pytest.mark.slow
def test_the_estimate_matches_the_closed_form_value_of_each_policy():
    """J(pi_c) = -c^2 (1 - gamma^L) / (1 - gamma) from the chain's first state, for constant
    policies c = 0.5 and 1.0 (two seeds each, one batch of four members)."""
    tr, episode = _chain(200)
    policy = fqe.stack_actors([_constant(0.5, 2), _constant(1.0, 2)])
    cfg = FQEConfig(steps=1500, lr=2e-3, batch=64, target_update=100, hidden=32)
    st, losses = fqe.fit(tr, policy, fqe.members_of(2, [0, 1]), cfg, GAMMA, Engine(False, 1))
    starts = fqe.episode_starts(episode)
    values = fqe.start_values(st, policy, tr.obs[starts])
    est = fqe.estimate(values, seed=0)
    truth = np.array([-c * c * (1 - GAMMA ** L) / (1 - GAMMA) for c in (0.5, 0.5, 1.0, 1.0)])
    np.testing.assert_allclose(est["value"], truth, rtol=0.05)
    assert losses[-1].max() < losses[0].max()  # the regression loss falls
    # episode starts, not window starts: every other state has less value left
    later = fqe.start_values(st, policy, tr.obs[starts + 2]).mean(1)
    assert np.all(later > np.asarray(est["value"]) + 0.2)
    assert all(lo <= v <= hi for v, lo, hi in zip(est["value"], est["ci_low"], est["ci_high"]))


def test_compare_scores_a_ranking_and_says_none_where_undefined():
    truth = np.array([-5.0, -3.0, -1.0, -2.0])
    good = fqe.compare(truth + 0.1, truth, seed=0, samples=200)
    assert good["spearman"]["value"] == pytest.approx(1.0)
    assert good["regret_at_1"]["value"] == 0.0
    assert good["mean_abs_error"]["value"] == pytest.approx(0.1)
    bad = fqe.compare(-truth, truth, seed=0, samples=200)
    assert bad["spearman"]["value"] == pytest.approx(-1.0)
    assert bad["regret_at_1"]["value"] == pytest.approx(4.0)  # picks -5 where -1 was best
    flat = fqe.compare(np.zeros(4), truth, seed=0, samples=200)
    assert flat["spearman"]["value"] is None and flat["spearman"]["ci_low"] is None


@pytest.mark.slow
def test_true_values_are_discounted_returns_from_the_training_reset():
    """The arm's truth rollouts: the same starts for every policy (common random numbers), a
    new start per rollout, and the discounted sum of the rewards."""
    from mlddpg.config.params import Params
    from mlddpg.evaluate.fqe_truth import true_values

    p = Params()
    actor = Actor(2, 18, 2, 16, [torch.Generator().manual_seed(i) for i in range(2)], True, 0.01)
    with torch.no_grad():
        actor.out.weight.zero_()
        actor.out.bias.zero_()  # both members: the same (zero) action
    v = true_values("arm2", p, "unrelated", actor.eval(), [3, 3], np.zeros(2), np.ones(2), 2, 0.99)
    assert v.shape == (2, 2) and np.all(v < 0)
    np.testing.assert_array_equal(v[0], v[1])  # the same seed's starts for both
    assert v[0, 0] != v[0, 1]  # each rollout its own start and references


def test_the_truth_runs_past_a_time_limit_as_fqe_bootstraps_through_it():
    """Pendulum-v1 cuts episodes at 200 steps; FQE's value goes on past the cut, so the truth's
    rollouts run until gamma^t < 1e-3: 688 steps at gamma 0.99; at 0.85 (45 steps) the env's
    own 200 stay."""
    from mlddpg.config.params import Params
    from mlddpg.envs.make import lasting
    from mlddpg.evaluate import fqe_truth

    p = Params()
    assert fqe_truth.horizon(0.99) == 688 and 0.99 ** 688 < 1e-3 <= 0.99 ** 687
    assert lasting(p, "Pendulum-v1", 688).gym.max_episode_steps == 688
    assert lasting(p, "Pendulum-v1", 45) is p and lasting(p, "arm2", 5000) is p
    actor = Actor(1, 3, 1, 8, [torch.Generator().manual_seed(0)], True, 0.01)
    with torch.no_grad():
        actor.out.weight.zero_()
        actor.out.bias.zero_()
    long, short = (fqe_truth.true_values("Pendulum-v1", p, "state", actor.eval(), [0], np.zeros(1),
                                         np.ones(1), 1, g)[0, 0] for g in (0.99, 0.85))
    rewards = []  # the same rollout by hand: reset from the truth's stream, zero torque
    import gymnasium as gym

    from mlddpg.common.seeding import numpy_rng
    env = gym.make("Pendulum-v1", max_episode_steps=688)
    env.reset(seed=int(numpy_rng(0, "fqe-truth/0/eval-noise").integers(2**31 - 1)))
    for _ in range(688):
        rewards.append(env.step(np.zeros(1, dtype=np.float32))[1])
    np.testing.assert_allclose(long, np.sum(0.99 ** np.arange(688) * rewards), rtol=1e-6)
    np.testing.assert_allclose(short, np.sum(0.85 ** np.arange(200) * rewards[:200]), rtol=1e-6)


@pytest.mark.slow
def test_convergence_is_recorded_without_changing_the_fit():
    tr, episode = _chain(200)
    policy = fqe.stack_actors([_constant(0.5, 2), _constant(1.0, 2)])
    starts = tr.obs[fqe.episode_starts(episode)]
    for steps, converged in ((1500, True), (200, False)):
        cfg = FQEConfig(steps=steps, lr=2e-3, batch=64, target_update=100, hidden=32)
        plain, _ = fqe.fit(tr, policy, fqe.members_of(2, [0, 1]), cfg, GAMMA, Engine(False, 1))
        st, _ = fqe.fit(tr, policy, fqe.members_of(2, [0, 1]), cfg, GAMMA, Engine(False, 1),
                        start_obs=starts)
        values = fqe.start_values(st, policy, starts)
        np.testing.assert_array_equal(values, fqe.start_values(plain, policy, starts))
        c = fqe.convergence(st.trace, fqe.convergence_window(cfg), steps)
        assert c["window"] == 100 and c["converged"] is converged, c
        # J read at every copy into Q' of the last two windows, the last reading the final J
        assert [n for n, _ in st.trace] == [steps - 100, steps]
        np.testing.assert_array_equal(st.trace[-1][1], values.mean(-1))


def test_convergence_compares_the_windows_means_not_two_readings():
    """A J that jitters +-10% around a level has converged; one that drifts 10% per window has not."""
    jitter = [(n, np.array([-20.0 * (1 + 0.1 * (-1) ** (n // 100))])) for n in range(100, 2001, 100)]
    c = fqe.convergence(jitter, 1000, 2000)
    assert c["samples"] == [10, 10] and c["converged"] and c["max_relative_change"] == 0.0
    drift = [(n, np.array([-20.0 - 2.0 * n / 1000])) for n in range(100, 2001, 100)]
    c = fqe.convergence(drift, 1000, 2000)
    assert not c["converged"] and abs(c["change"][0] + 2.0) < 1e-12
    assert abs(c["max_relative_change"] - 2.0 / 23.1) < 1e-12
    assert not fqe.convergence(drift[-1:], 1000, 2000)["converged"]  # one window read: not judged


def test_the_unconverged_warning_names_the_run_and_the_change():
    from mlddpg.evaluate.fqe_format import unconverged

    conv = {"window": 200, "max_relative_change": 0.31, "threshold": 0.05, "converged": False}
    doc = {"run": "data/runs/x", "converged": False, "fqe": {"steps": 2000},
           "data": [{"convergence": conv}]}
    assert unconverged(doc) == ("FQE of data/runs/x had not converged: an estimate's mean over the "
                                "last 200 of 2,000 regression steps moved by 31% from the 200 before "
                                "(more than 5%): do not trust its values as they stand (more "
                                "fqe.steps, --steps, may help; docs/fqe.md \"Convergence\")")
    assert unconverged(doc | {"converged": True}) is None and unconverged({"run": "old"}) is None
    assert fqe.convergence_window(FQEConfig(steps=20000, target_update=100)) == 2000
    assert fqe.convergence_window(FQEConfig(steps=40, target_update=20)) == 20
    assert fqe.convergence_window(FQEConfig(steps=150, target_update=100)) == 75  # two windows fit
