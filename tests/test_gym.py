"""Any Gymnasium env with Box actions (Pendulum-v1, Reacher-v5) and Minari datasets in and out."""

import json
import warnings

import gymnasium as gym
import numpy as np
import pytest
import torch
from typer.testing import CliRunner

from mlddpg.cli import app
from mlddpg.config.params import Params
from mlddpg.data import collect, erd
from mlddpg.envs.make import make_builders, make_task

runner = CliRunner()


class _DictObs(gym.Env):
    observation_space = gym.spaces.Dict({"x": gym.spaces.Box(-1, 1, (2,))})
    action_space = gym.spaces.Box(-1, 1, (1,))


if "mlddpg-test/DictObs-v0" not in gym.registry:
    gym.register("mlddpg-test/DictObs-v0", entry_point=_DictObs, max_episode_steps=10)


def _ok(args):
    r = runner.invoke(app, args)
    assert r.exit_code == 0, r.output
    return r


@pytest.fixture()
def params(tmp_path):
    p = tmp_path / "params.yaml"
    p.write_text("report: {final_steps: 200}\n")
    return str(p)


def test_observation_types_from_the_env_spaces():
    b = make_builders("Pendulum-v1", Params())
    assert (b["state"].dim, b["unrelated"].dim, b["redundant"].dim) == (3, 3 + 2 * 3, 4 * 3 + 3 * 1)
    data = collect.collect(Params(), "Pendulum-v1", 450, seed=1)
    red = data.arrays["obs_redundant"]
    first = np.flatnonzero(data.arrays["step"] == 0)
    np.testing.assert_array_equal(red[first[1], 3:], 0.0)  # zero-padded at an episode's start
    np.testing.assert_allclose(red[first[1], :3], data.arrays["state"][first[1]], rtol=1e-6)
    np.testing.assert_allclose(data.arrays["obs_unrelated"][:, :3], data.arrays["state"], rtol=1e-6)
    longer = collect.collect(Params(), "Pendulum-v1", 900, seed=1)  # prefixes see the same noise
    for k in ("obs_unrelated", "obs_redundant", "reward", "action"):
        np.testing.assert_array_equal(longer.arrays[k][:450], data.arrays[k])


def test_exploration_sits_at_a_fifth_of_the_half_range():
    data = collect.collect(Params(), "Pendulum-v1", 6000, seed=0)
    a = data.arrays["action"][:, 0]  # Pendulum's torque in [-2, 2]: std 0.4 around 0
    assert abs(a.mean()) < 0.05 and 0.34 < a.std() < 0.46, (a.mean(), a.std())
    task = make_task("Pendulum-v1", Params(), "eval")
    np.testing.assert_array_equal(task.rest_action, [0.0])


@pytest.mark.slow
def test_pendulum_end_to_end_through_the_cli(tmp_path, params):
    d = tmp_path
    _ok(["collect", "--env", "Pendulum-v1", "--size", "1200", "--out", str(d / "erd.npz"),
         "--params", params])
    common = ["--data", str(d / "erd.npz"), "--size", "1200", "--seeds", "0-1", "--params", params]
    _ok(["pretrain", *common, "--steps", "100", "--out", str(d / "m.pt")])
    for algo in ("ddpg", "mlddpg"):
        _ok(["train", "--algo", algo, *common, "--steps", "200", "--model", str(d / "m.pt"),
             "--out", str(d / "runs" / algo)])
    _ok(["eval", str(d / "runs" / "mlddpg"), "--out", str(d / "ev"), "--params", params])
    ev = json.loads((d / "ev" / "eval.json").read_text())
    assert ev["seeds"][0]["episodes"] == 5 and ev["seeds"][0]["final_distance"] is None
    assert (d / "ev" / "eval.rrd").stat().st_size > 1000 and (d / "ev" / "fig4.png").exists()
    _ok(["report", "--runs", str(d / "runs"), "--out", str(d / "rep"), "--evals", str(d / "ev"),
         "--params", params])
    md = (d / "rep" / "report.md").read_text()
    assert "| Pendulum-v1 | unrelated | 1.2K | ML-DDPG | 2 |" in md
    assert (d / "rep" / "figures" / "fig3-Pendulum-v1.png").exists()
    curve = np.loadtxt(d / "runs" / "ddpg" / "curve.csv", delimiter=",", skiprows=1)
    assert curve.shape == (4, 9) and np.isnan(curve[:, 4]).all()  # no tip distance here


@pytest.mark.slow
def test_reacher_collect_and_a_short_training(tmp_path, params):
    _ok(["collect", "--env", "Reacher-v5", "--size", "500", "--out", str(tmp_path / "r.npz"),
         "--params", params])
    data = erd.load(tmp_path / "r.npz")
    assert data.meta["obs_dims"] == {"unrelated": 30, "redundant": 46} and data.meta["action_dim"] == 2
    _ok(["train", "--algo", "ddpg", "--data", str(tmp_path / "r.npz"), "--size", "500", "--seeds",
         "0-1", "--steps", "100", "--out", str(tmp_path / "run"), "--params", params])
    assert torch.load(tmp_path / "run" / "policy.pt", weights_only=True)["plant"]["id"] == "Reacher-v5"


@pytest.mark.parametrize("env, match", [("CartPole-v1", "needs bounded Box actions"),
                                        ("mlddpg-test/DictObs-v0", "needs a flat Box observation"),
                                        ("NoSuchEnv-v9", "NoSuchEnv")])
def test_unsupported_envs_are_one_line_and_exit_2(tmp_path, params, env, match):
    r = runner.invoke(app, ["collect", "--env", env, "--size", "10", "--out", str(tmp_path / "x.npz"),
                            "--params", params])
    assert r.exit_code == 2 and match in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.output
    assert not (tmp_path / "x.npz").exists()


@pytest.mark.slow
def test_minari_round_trip(tmp_path, params, monkeypatch):
    import minari

    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path / "minari"))
    (tmp_path / "minari").mkdir()
    _ok(["collect", "--env", "Pendulum-v1", "--size", "800", "--out", str(tmp_path / "p.npz"),
         "--params", params])
    _ok(["export", "--minari", "mlddpg/pendulum-ou-v0", "--data", str(tmp_path / "p.npz"),
         "--params", params])
    _ok(["collect", "--minari", "mlddpg/pendulum-ou-v0", "--out", str(tmp_path / "back.npz"),
         "--params", params])  # the export recorded its env: no --eval-env
    a, b = erd.load(tmp_path / "p.npz"), erd.load(tmp_path / "back.npz")
    np.testing.assert_array_equal(a.arrays["reward"], b.arrays["reward"])
    np.testing.assert_allclose(a.arrays["state"], b.arrays["state"], rtol=1e-6)
    assert b.meta["env"] == "Pendulum-v1" and b.meta["episodes"] == a.meta["episodes"]
    _ok(["train", "--algo", "ddpg", "--data", str(tmp_path / "back.npz"), "--size", "800", "--seeds",
         "0", "--steps", "100", "--out", str(tmp_path / "run"), "--params", params])
    _ok(["export", "--minari", "mlddpg/pendulum-back-v0", "--data", str(tmp_path / "back.npz"),
         "--params", params])
    ds = minari.load_dataset("mlddpg/pendulum-back-v0")
    rewards = np.concatenate([ep.rewards for ep in ds.iterate_episodes()])
    np.testing.assert_array_equal(rewards, a.arrays["reward"])
    assert ds.spec.env_spec.id == "Pendulum-v1"


@pytest.mark.slow
def test_an_exported_arm_erd_comes_back_as_the_arm(tmp_path, params, monkeypatch):
    """export -> collect --minari is the identity on an arm ERD (o_unrelated's noise draws and
    o_redundant's histories included); the re-import evaluates on the arm without --eval-env,
    Minari rebuilds the arm with the ERD's constants, and nothing prints a warning."""
    import minari

    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path / "minari"))
    (tmp_path / "minari").mkdir()
    (tmp_path / "arm.yaml").write_text("arm2: {gear: [20.0, 10.0]}\n")
    arm = ["--params", str(tmp_path / "arm.yaml")]
    _ok(["collect", "--env", "arm2", "--size", "2000", "--out", str(tmp_path / "a.npz"), *arm])
    r = _ok(["export", "--minari", "me/arm-ou-v0", "--obs", "unrelated", "--data",
             str(tmp_path / "a.npz"), "--author", "a tester", *arm])
    r2 = _ok(["collect", "--minari", "me/arm-ou-v0", "--out", str(tmp_path / "b.npz"), "--params", params])
    assert "warn" not in (r.output + r2.output).lower(), r.output + r2.output
    a, b = erd.load(tmp_path / "a.npz"), erd.load(tmp_path / "b.npz")
    assert sorted(a.arrays) == sorted(b.arrays)
    for k in a.arrays:
        assert a.arrays[k].dtype == b.arrays[k].dtype and np.array_equal(a.arrays[k], b.arrays[k]), k
    assert b.meta["env"] == "arm2" and b.meta["env_params"] == a.meta["env_params"]
    assert b.meta["source"] == {"minari": "me/arm-ou-v0"}
    ds = minari.load_dataset("me/arm-ou-v0")
    env = ds.recover_environment()
    assert env.unwrapped.cfg.gear == (20.0, 10.0) and env.observation_space.shape == (18,)
    _ok(["train", "--algo", "ddpg", "--data", str(tmp_path / "b.npz"), "--obs", "redundant",
         "--size", "2000", "--seeds", "0", "--steps", "100", "--eval-interval", "50",
         "--out", str(tmp_path / "run"), *arm])
    curve = (tmp_path / "run" / "curve.csv").read_text().splitlines()
    assert len(curve) == 3, curve  # the header and two evaluations on the arm


@pytest.mark.slow
def test_a_reexported_dataset_without_an_env_takes_eval_env_and_a_foreign_record_is_refused(
        tmp_path, params, monkeypatch):
    """An ERD imported from a dataset that names no env keeps naming none through export and
    re-import; there --eval-env gives it one. A record of another ERD format version is one
    line, exit 2."""
    import minari
    from minari.data_collector import EpisodeBuffer

    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path / "minari"))
    (tmp_path / "minari").mkdir()
    rng = np.random.default_rng(0)
    eps = [EpisodeBuffer(id=i, observations=rng.normal(size=(21, 3)).astype(np.float32),
                         actions=rng.uniform(-2, 2, (20, 1)).astype(np.float32),
                         rewards=rng.normal(size=20).tolist(), terminations=[False] * 20,
                         truncations=[False] * 19 + [True]) for i in range(3)]
    with warnings.catch_warnings():  # Minari's advice on such a dataset (no env, no eval env)
        warnings.simplefilter("ignore", UserWarning)
        minari.create_dataset_from_buffers("me/noenv-v0", eps, observation_space=gym.spaces.Box(
            -np.inf, np.inf, (3,), np.float32), action_space=gym.spaces.Box(-2, 2, (1,), np.float32),
            algorithm_name="test", author="t", author_email="t", code_permalink="t", description="t")
    _ok(["collect", "--minari", "me/noenv-v0", "--out", str(tmp_path / "a.npz"), "--params", params])
    assert erd.load(tmp_path / "a.npz").meta["evaluation"] is False
    _ok(["export", "--minari", "me/noenv-back-v0", "--data", str(tmp_path / "a.npz"), "--params", params])
    _ok(["collect", "--minari", "me/noenv-back-v0", "--out", str(tmp_path / "b.npz"), "--params", params])
    assert erd.load(tmp_path / "b.npz").meta["evaluation"] is False
    _ok(["collect", "--minari", "me/noenv-back-v0", "--eval-env", "Pendulum-v1", "--out",
         str(tmp_path / "c.npz"), "--params", params])
    c = erd.load(tmp_path / "c.npz")
    assert c.meta["env"] == "Pendulum-v1" and c.meta["evaluation"] is True
    a = erd.load(tmp_path / "a.npz")
    np.testing.assert_array_equal(c.arrays["obs_unrelated"], a.arrays["obs_unrelated"])
    meta = tmp_path / "minari" / "me" / "noenv-back-v0" / "data" / "metadata.json"
    record = json.loads(meta.read_text())
    record["mlddpg_erd"]["version"] = 99
    meta.write_text(json.dumps(record))
    r = runner.invoke(app, ["collect", "--minari", "me/noenv-back-v0", "--out", str(tmp_path / "d.npz"),
                            "--params", params])
    assert r.exit_code == 2 and "version 99" in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.output


def test_mujoco_s_repeated_compiler_warning_is_shown_once(capfd):
    from mlddpg.config.plant_constants import GymConfig
    from mlddpg.envs import native_output
    from mlddpg.envs.from_gym import make_env

    native_output._SEEN.clear()
    for _ in range(3):
        make_env(GymConfig(id="HalfCheetah-v5")).close()
    err = capfd.readouterr().err
    assert err.count("settotalmass") == 1, err
    assert list(native_output._SEEN.values()) == [3]
    assert native_output.emit("a\n\nb\na\n") == ["a", "b"] and native_output._SEEN["a"] == 2
    native_output._SEEN.clear()
