"""The octopus arm against the expected behaviour of docs/plants.md#the-octopus-arm."""


import gymnasium as gym
import mujoco
import numpy as np
import pytest
from envcheck import INFINITE_BOUNDS, KNOWN, only_the_known_warning, strict_check_env

import mlddpg.envs.make  # noqa: F401  (registers the envs)
from mlddpg.common.errors import SimulationError
from mlddpg.config.params import OctopusConfig, Params
from mlddpg.data import collect
from mlddpg.envs.octopus import MUSCLES, OctopusTask, _areas, compartments, inside


@pytest.fixture(scope="module")
def task():
    return OctopusTask(OctopusConfig())


def _tip(task) -> np.ndarray:
    p = task.plant.positions()
    return 0.5 * (p[12, 0] + p[12, 1])


def _run(task, u, n):
    task.reset(None)
    for _ in range(n):
        out = task.step(u)
    return out


def _pattern(kind: str, level: float = 1.0) -> np.ndarray:
    u = np.zeros(36)
    u[MUSCLES.index(kind)::3] = level
    return u


def test_table_one_dims_and_layout():
    for obs_type, dim in (("unrelated", 192), ("redundant", 308)):
        env = gym.make("mlddpg/OctopusArm-v0", obs_type=obs_type)
        obs, info = env.reset(seed=0)
        assert obs.shape == (dim,) == env.observation_space.shape
        assert env.action_space.shape == (36,) and env.action_space.low.min() == 0
        s = info["state"]
        assert s.shape == (96,)
        # node by node: upper 1..12, then lower 1..12, each (x, y, xdot, ydot); straight at rest
        np.testing.assert_allclose(s[:4], [1, 1, 0, 0])
        np.testing.assert_allclose(s[11 * 4 : 12 * 4], [12, 1, 0, 0])
        np.testing.assert_allclose(s[12 * 4 : 13 * 4], [1, 0, 0, 0])
    obs, _ = gym.make("mlddpg/OctopusArm-v0", obs_type="unrelated").reset(seed=0)
    np.testing.assert_allclose(obs[:96], s, atol=1e-6)  # o_unrelated = [state, 96 noise inputs]


def test_action_order_per_compartment(task):
    """Action 3 (i - 1) + j drives muscle j (dorsal, transversal, ventral) of compartment i."""
    m, d = task.plant.model, task.plant.data
    for index, (kind, comp) in ((0, ("dorsal", 1)), (4, ("transversal", 2)), (35, ("ventral", 12))):
        u = np.zeros(36)
        u[index] = 1.0
        _run(task, u, 1)
        rest = OctopusTask(OctopusConfig())
        _run(rest, np.zeros(36), 1)
        change = d.ten_length - rest.plant.data.ten_length
        assert np.argmin(change) == m.tendon(f"{kind}_{comp}").id


def test_rest_stays_straight(task):
    _run(task, np.zeros(36), 10)
    p = task.plant.positions()
    # straight: the midline stays at y = 0.5 (the passive muscles only squeeze it a little)
    np.testing.assert_allclose(0.5 * (p[:, 0, 1] + p[:, 1, 1]), 0.5, atol=1e-9)
    assert np.abs(p[:, 0, 1] - p[:, 1, 1] - 1).max() < 0.2
    assert abs(_tip(task)[0] - 12.0) < 0.15                    # a small drift along the arm


def test_ventral_contraction_bends_down(task):
    _run(task, _pattern("ventral"), 10)
    np.testing.assert_allclose(_tip(task), [10.1, -0.3], atol=0.25)


def test_transversal_contraction_lengthens(task):
    _run(task, _pattern("transversal"), 10)
    tip = _tip(task)
    assert abs(tip[0] - 15.0) < 0.5 and abs(tip[1] - 0.5) < 1e-6


def test_areas_preserved_under_random_activation(task):
    rng = np.random.default_rng(0)
    task.reset(None)
    worst = 0.0
    for _ in range(500):
        task.step(rng.uniform(0, 1, 36))
        worst = max(worst, np.abs(_areas(task.plant.positions()) - 1.0).max())
    assert worst < 0.05


def test_fixed_pattern_reaches_the_food(task):
    task.reset(None)
    u = _pattern("ventral")  # full ventral contraction curls the arm onto (10, -1)
    rewards = []
    for _ in range(30):
        r, terminated, truncated = task.step(u)
        rewards.append(r)
        if terminated:
            break
    assert terminated and not truncated and 16 <= len(rewards) <= 20, len(rewards)
    # the touching step earns the bonus: r = (B - 2) - D = -D; before it r = -2 - D
    assert rewards[-1] == pytest.approx(-task.distance())
    assert all(r < -2 for r in rewards[:-1])
    assert inside(task.plant.food, compartments(task.plant.positions())).any()


def test_point_in_quadrilateral():
    quad = np.array([[[0, 0], [1, 0], [1, 1], [0, 1]]], dtype=float)
    assert inside(np.array([0.5, 0.5]), quad)[0] and not inside(np.array([1.5, 0.5]), quad)[0]


def test_unstable_simulation_raises():
    t = OctopusTask(OctopusConfig())
    t.plant.model.opt.timestep = 5.0  # far past the stable step
    t.reset(None)
    with pytest.raises(SimulationError, match="unstable"):
        for _ in range(20):
            t.step(np.ones(36))


# Gymnasium's check_env mostly warns; here every warning is an error. The one it raises today:
# TaskEnv (mlddpg/envs/as_gym.py) declares Box(-inf, inf) observation bounds.
def _octopus(obs_type):
    return gym.make("mlddpg/OctopusArm-v0", obs_type=obs_type).unwrapped


@pytest.mark.parametrize("obs_type", ["unrelated", "redundant"])
def test_check_env_passes(obs_type):
    """Every check_env warning but the known one (below) is an error."""
    strict_check_env(_octopus(obs_type), allow=(INFINITE_BOUNDS,), skip_render_check=True)


@pytest.mark.xfail(strict=True, raises=UserWarning, reason=KNOWN)
@pytest.mark.parametrize("obs_type", ["unrelated", "redundant"])
def test_check_env_without_warnings(obs_type):
    only_the_known_warning(_octopus(obs_type), skip_render_check=True)


def test_octopus_erd_collects_with_ou_around_half():

    data = collect.collect(Params(), "octopus", 150, seed=0)
    assert data.arrays["obs_redundant"].shape == (150, 308)
    assert data.arrays["obs_unrelated"].shape == (150, 192)
    a = data.arrays["action"]
    assert a.min() >= 0 and a.max() <= 1 and abs(a.mean() - 0.5) < 0.1
    assert data.meta["episode_steps"] == 100 and data.arrays["episode"].max() >= 1


def test_other_models_unaffected_by_the_octopus_callback(task):
    """The passive callback is global in MuJoCo; the 2-link arm compiles and steps as before."""
    from mlddpg.envs.arm2 import TwoLinkArmTask

    _run(task, _pattern("ventral"), 2)
    arm = TwoLinkArmTask(Params().arm2, "eval")
    arm.reset(np.random.default_rng(0))
    arm.step(np.zeros(2))
    assert mujoco.get_mjcb_passive() is None
