
import gymnasium as gym
import mujoco
import numpy as np
import pytest
from envcheck import INFINITE_BOUNDS, KNOWN, only_the_known_warning, strict_check_env

import mlddpg.envs.make  # noqa: F401  (registers the envs)
from mlddpg.common.errors import ConfigError
from mlddpg.config.params import Arm2Config
from mlddpg.envs.arm2 import TwoLinkArm, forward_kinematics


@pytest.mark.parametrize("obs_type,dim", [("unrelated", 18), ("redundant", 24)])
def test_table1_dims(obs_type, dim):
    env = gym.make("mlddpg/TwoLinkArm-v0", obs_type=obs_type)
    assert env.observation_space.shape == (dim,)
    assert env.action_space.shape == (2,)
    obs, info = env.reset(seed=1)
    assert obs.shape == (dim,) and obs.dtype == np.float32
    assert info["state"].shape == (6,)
    obs, _, _, _, info = env.step(env.action_space.sample())
    assert obs.shape == (dim,) and info["state"].shape == (6,)


# Gymnasium's check_env mostly warns; here every warning is an error. The one it raises today:
# TaskEnv (mlddpg/envs/as_gym.py) declares Box(-inf, inf) observation bounds.
def _arm(obs_type):
    # through gym.make, so that the env has a spec and check_env runs its close check
    env = gym.make("mlddpg/TwoLinkArm-v0", obs_type=obs_type).unwrapped
    assert isinstance(env, TwoLinkArm)
    return env


@pytest.mark.parametrize("obs_type", ["unrelated", "redundant"])
def test_check_env(obs_type):
    """Every check_env warning but the known one (below) is an error."""
    strict_check_env(_arm(obs_type), allow=(INFINITE_BOUNDS,))


@pytest.mark.xfail(strict=True, raises=UserWarning, reason=KNOWN)
@pytest.mark.parametrize("obs_type", ["unrelated", "redundant"])
def test_check_env_without_warnings(obs_type):
    only_the_known_warning(_arm(obs_type))


def _episode(env, seed, n=300):
    obs, info = env.reset(seed=seed)
    rng = np.random.default_rng(99)
    out = [obs]
    for _ in range(n):
        obs, r, _, _, info = env.step(rng.uniform(-1, 1, 2))
        out.append(np.r_[obs, r, info["state"]])
    return np.concatenate(out)


def test_same_seed_same_episode_different_seed_differs():
    a = _episode(TwoLinkArm("unrelated"), 3)
    b = _episode(TwoLinkArm("unrelated"), 3)
    c = _episode(TwoLinkArm("unrelated"), 4)
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)


def test_reward_from_named_sites():
    env = TwoLinkArm("unrelated", params=Arm2Config(velocity_weight=0.05))
    env.reset(seed=0)
    m, d = env.task.plant.model, env.task.plant.data
    rng = np.random.default_rng(0)
    for _ in range(200):
        p_ref = env.task.state()[4:]
        _, r, _, _, info = env.step(rng.uniform(-1, 1, 2))
        tip = d.site("tip").xpos[[0, 2]]
        thetadot = np.array([d.joint("shoulder").qvel[0], d.joint("elbow").qvel[0]])
        expected = -(np.linalg.norm(tip - p_ref) + 0.05 * np.linalg.norm(thetadot))
        assert r == pytest.approx(expected, abs=1e-12)
        np.testing.assert_allclose(info["state"][2:4], thetadot)
    assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "tip") >= 0


def test_tip_matches_forward_kinematics():
    cfg = Arm2Config(link_length=(1.0, 0.7))
    env = TwoLinkArm("redundant", params=cfg)
    env.reset(seed=0)
    rng = np.random.default_rng(1)
    for _ in range(300):
        _, _, _, _, info = env.step(rng.uniform(-1, 1, 2))
        np.testing.assert_allclose(info["tip"], forward_kinematics(info["state"][:2], (1.0, 0.7)),
                                   atol=1e-9)
    # hanging straight down at rest; theta_1 = pi/2 points the arm along +x
    np.testing.assert_allclose(forward_kinematics([0, 0]), [0, -2])
    np.testing.assert_allclose(forward_kinematics([np.pi / 2, 0]), [2, 0], atol=1e-12)


def test_gravity_and_limits():
    env = TwoLinkArm("unrelated")
    env.reset(seed=0)
    env.task.plant.reset(np.array([0.5, 0.0]))
    for _ in range(200):  # no torque: swings back down and settles (damped)
        _, _, _, _, info = env.step(np.zeros(2))
    assert np.abs(info["state"][:2]).max() < 0.1
    for _ in range(200):  # full torque: held inside the hinge limits
        _, _, _, _, info = env.step(np.ones(2))
    assert np.all(info["state"][:2] <= np.pi / 2 + 0.05)
    assert info["state"][0] > 1.0


def test_episode_length_and_references():
    env = TwoLinkArm("unrelated", reference="eval")
    obs, info = env.reset(seed=0)
    refs, truncated, n = [info["state"][4:]], False, 0
    while not truncated:
        obs, r, terminated, truncated, info = env.step(np.zeros(2))
        refs.append(info["state"][4:])
        n += 1
        assert not terminated
    assert n == 1000
    changes = np.flatnonzero(np.any(np.diff(np.array(refs), axis=0) != 0, axis=1)) + 1
    np.testing.assert_array_equal(changes, [150, 300, 450, 600, 750, 900])
    # the evaluation reference does not depend on the episode seed; the training one does
    env.reset(seed=5)
    np.testing.assert_array_equal(env.task.state()[4:], refs[0])
    train = TwoLinkArm("unrelated", reference="train")
    _, i1 = train.reset(seed=1)
    _, i2 = train.reset(seed=2)
    assert not np.allclose(i1["state"][4:], i2["state"][4:])
    # references are reachable tips of poses within +-0.5 rad
    assert np.all(np.linalg.norm(np.array(refs), axis=1) > 2 * np.cos(0.5) - 1e-9)


def test_observation_layout():
    env = TwoLinkArm("redundant")
    obs, info = env.reset(seed=0)
    np.testing.assert_allclose(obs[:12], np.tile(info["state"][:2], 6), atol=1e-7)
    np.testing.assert_array_equal(obs[12:22], 0)
    a1, a2 = np.array([0.5, -0.25]), np.array([-1.0, 1.0])
    env.step(a1)
    obs, _, _, _, info = env.step(a2)
    np.testing.assert_allclose(obs[12:16], np.r_[a2, a1], atol=1e-7)
    np.testing.assert_allclose(obs[:2], info["state"][:2], atol=1e-6)
    np.testing.assert_allclose(obs[22:], info["state"][4:], atol=1e-6)
    u = TwoLinkArm("unrelated")
    obs, info = u.reset(seed=0)
    np.testing.assert_allclose(obs[:4], info["state"][:4], atol=1e-7)
    np.testing.assert_allclose(obs[16:], info["state"][4:], atol=1e-6)
    noise = np.array([u.step(np.zeros(2))[0][4:16] for _ in range(2000)])
    assert abs(noise.mean()) < 0.02 and abs(noise.std() - 1) < 0.02


def test_bad_obs_type():
    with pytest.raises(ConfigError, match="obs_type"):
        TwoLinkArm(obs_type="pixels")
