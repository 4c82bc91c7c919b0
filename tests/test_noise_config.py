import dataclasses
from pathlib import Path

import numpy as np
import pytest

from mlddpg.common.errors import ConfigError
from mlddpg.common.noise import OUNoise, for_range, stationary_variance
from mlddpg.config.params import OUConfig, Params, build, load_params


def test_ou_reproducible():
    a = OUNoise(2, 0.6, 0.3, np.random.default_rng(7))
    b = OUNoise(2, 0.6, 0.3, np.random.default_rng(7))
    xa = np.array([a.sample() for _ in range(100)])
    xb = np.array([b.sample() for _ in range(100)])
    np.testing.assert_array_equal(xa, xb)
    c = OUNoise(2, 0.6, 0.3, np.random.default_rng(8))
    assert not np.allclose(xa, [c.sample() for _ in range(100)])


def _var(theta, sigma, n=200_000):
    ou = OUNoise(1, theta, sigma, np.random.default_rng(0))
    x = np.array([ou.sample()[0] for _ in range(n)])[1000:]
    return x.var()


def test_ou_stationary_variance():
    # exact discrete-time value sigma^2 / (2 theta - theta^2) at the arm's settings
    assert _var(0.6, 0.3) == pytest.approx(stationary_variance(0.6, 0.3), rel=0.03)
    # for small theta it is close to the continuous-time sigma^2 / (2 theta)
    assert _var(0.02, 0.1) == pytest.approx(0.1**2 / (2 * 0.02), rel=0.1)


def test_ou_mean_reverts_to_mu():
    ou = OUNoise(3, 0.05, 0.15, np.random.default_rng(1), mu=0.5)
    x = np.array([ou.sample() for _ in range(50_000)])
    assert np.abs(x[1000:].mean(0) - 0.5).max() < 0.1


def test_exploration_from_the_action_range():
    """for_range: mu at the range's centre, stationary std = fraction x half range, so with
    1/5 the range's ends sit at 5 std of the exploration (the paper's Sec. III-D)."""
    arm = for_range(-1.0, 1.0, 0.6, 0.2, np.random.default_rng(3), 2)
    x = np.array([arm.sample() for _ in range(100_000)])[100:]
    np.testing.assert_allclose(x.mean(0), 0.0, atol=0.01)
    np.testing.assert_allclose(x.std(0), 0.2, rtol=0.02)
    octo = for_range(0.0, 1.0, 0.05, 0.2, np.random.default_rng(4), 3)
    y = np.array([octo.sample() for _ in range(200_000)])[2000:]
    np.testing.assert_allclose(y.mean(0), 0.5, atol=0.01)
    np.testing.assert_allclose(y.std(0), 0.1, rtol=0.05)
    per_dim = for_range(np.array([-2.0, 0.0]), np.array([2.0, 1.0]), 0.6, 0.2,
                        np.random.default_rng(5), 2)
    z = np.array([per_dim.sample() for _ in range(50_000)])[100:]
    np.testing.assert_allclose(z.std(0), [0.4, 0.1], rtol=0.03)
    np.testing.assert_allclose(z.mean(0), [0.0, 0.5], atol=0.01)


def _episode_std(start: str, episodes: int = 400, steps: int = 100) -> float:
    ou = for_range(0.0, 1.0, 0.05, 0.2, np.random.default_rng(6), 4, start=start)
    x = []
    for _ in range(episodes):
        ou.reset()
        x += [ou.sample() for _ in range(steps)]
    return float(np.std(x))


def test_stationary_start_keeps_the_episodes_at_the_stationary_std():
    """The octopus's slow OU (theta 0.05) over 100-step episodes: started at the centre, the
    data's std falls ~5% short of the stationary 0.1; started from the stationary
    distribution, it is 0.1."""
    assert _episode_std("stationary") == pytest.approx(0.1, rel=0.015)
    assert _episode_std("centre") < 0.097
    first = for_range(0.0, 1.0, 0.05, 0.2, np.random.default_rng(2), 20_000, start="stationary")
    x0 = first.reset()
    assert x0.std() == pytest.approx(0.1, rel=0.02) and abs(x0.mean() - 0.5) < 0.003
    assert (for_range(0.0, 1.0, 0.05, 0.2, np.random.default_rng(2), 3).reset() == 0.5).all()
    with pytest.raises(ConfigError, match="ou.start"):
        OUConfig(theta=0.05, start="middle")


def test_params_file_round_trip(tmp_path):
    """A params file in tmp_path: what it sets, the rest stays at the built-in defaults."""
    p = Params()
    assert p.arm2.gear == (24.5, 12.25) and p.arm2.substeps == 10 and p.arm2.episode_steps == 1000
    assert p.arm2.ou.theta == 0.6
    assert p.octopus.ou == OUConfig(theta=0.05, std_fraction=0.2, start="stationary")
    f = tmp_path / "params.yaml"
    f.write_text("# empty\n")
    assert load_params(f) == p
    f.write_text("collect: {size: 30000}\ntrain: {steps: 3000}\ngrid: {size: [15000, 30000]}\n"
                 "arm2: {gear: [10, 5], ou: {theta: 0.6, std_fraction: 0.25}}\n")
    q = load_params(f)
    assert q.collect.size == 30000 and q.train.steps == 3000 and q.grid.size == (15000, 30000)
    assert q.arm2.gear == (10.0, 5.0) and q.arm2.ou == OUConfig(theta=0.6, std_fraction=0.25)
    assert q.arm2.velocity_weight == p.arm2.velocity_weight and q.octopus == p.octopus
    assert q.collect.seed == p.collect.seed and q.train.gamma == p.train.gamma
    assert q.grid.algo == p.grid.algo and q.network == p.network and q.report == p.report


def test_repo_params_file_keeps_the_plants():
    """The repository's params.yaml parses, and its plants are the built-in defaults: the
    protocol values (sizes, steps, tau, ...) are what `make paper` rewrites, so only these are
    checked here."""
    p = load_params(Path(__file__).resolve().parents[1] / "params.yaml")
    assert p.arm2 == Params().arm2 and p.octopus == Params().octopus


@pytest.mark.parametrize("text,match", [
    ("arm2: {gearz: [1, 2]}", "unknown key params.arm2.gearz"),
    ("arm2: {gear: 3}", "params.arm2.gear must be a list"),
    ("arm2: {n_noise: 1.5}", "params.arm2.n_noise must be an integer"),
    ("collect: {size: -5}", "collect.size must be > 0"),
    ('collect: {env: ""}', "unknown env ''"),
    ("grid: {obs: [pixels]}", "unknown grid.obs 'pixels'"),
    ("arm2: {ou: {theta: 0, std_fraction: 0.2}}", "ou.theta must be in"),
    ("arm2: {ou: {theta: 0.5, sigma: 0.3}}", "unknown key params.arm2.ou.sigma"),
    ("arm2: {ou: {std_fraction: 0.5}}", "missing 1 required"),
    ("bogus: 1", "unknown key params.bogus"),
    ("arm2: [1", "not valid YAML"),
])
def test_params_errors(tmp_path, text, match):
    f = tmp_path / "p.yaml"
    f.write_text(text)
    with pytest.raises(ConfigError, match=match):
        load_params(f)


def test_missing_explicit_params_file(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        load_params(tmp_path / "nope.yaml")


def test_build_is_frozen():
    p = build(Params, {"arm2": {"velocity_weight": 0.1}})
    assert p.arm2.velocity_weight == 0.1
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.arm2.velocity_weight = 1.0


def test_plants_recorded_before_the_range_rule_still_load():
    """ERDs, runs and policies written before the exploration was derived from the action
    range recorded ou: {theta, sigma, mu} (and gym: ou_theta, ou_std_fraction): they read as the
    same process in today's keys, so their plant is rebuilt and compared correctly."""
    from mlddpg.common.errors import DataError
    from mlddpg.common.schema import to_dict
    from mlddpg.config.params import Params
    from mlddpg.config.plant_constants import Arm2Config, GymConfig, OctopusConfig, upgrade_recorded
    from mlddpg.envs.make import plant_differences, with_plant

    old_arm = to_dict(Arm2Config()) | {"gear": [15.0, 7.5],
                                       "ou": {"theta": 0.6, "sigma": 0.3, "mu": 0.0}}
    p = with_plant(Params(), "arm2", old_arm)
    assert p.arm2.gear == (15.0, 7.5)
    assert p.arm2.ou.std_fraction == pytest.approx(0.3 / np.sqrt(0.84))  # std 0.327 of half 1
    diff = plant_differences(Params(), "arm2", old_arm)
    assert any(d.startswith("arm2.gear") for d in diff) and any("arm2.ou" in d for d in diff)
    same = to_dict(Arm2Config()) | {"ou": {"theta": 0.6, "sigma": 0.2 * np.sqrt(0.84), "mu": 0.0}}
    assert upgrade_recorded(Arm2Config, same)["ou"]["std_fraction"] == pytest.approx(0.2)
    octo = upgrade_recorded(OctopusConfig, {"ou": {"theta": 0.05, "sigma": 0.15, "mu": 0.5}})
    assert octo["ou"]["std_fraction"] == pytest.approx(0.15 / np.sqrt(0.0975) / 0.5)
    gym = upgrade_recorded(GymConfig, {"id": "Pendulum-v1", "ou_theta": 0.6, "ou_std_fraction": 0.2})
    assert gym == {"id": "Pendulum-v1", "ou": {"theta": 0.6, "std_fraction": 0.2}}
    # a record without ou.start started at the centre: the arm's default (left out of records)
    # still matches it, the octopus's stationary start does not
    arm_old = to_dict(Arm2Config()) | {"ou": {"theta": 0.6, "std_fraction": 0.2}}
    assert not plant_differences(Params(), "arm2", arm_old)
    octo_old = to_dict(OctopusConfig()) | {"ou": {"theta": 0.05, "std_fraction": 0.2}}
    assert plant_differences(Params(), "octopus", octo_old) == [
        "octopus.ou: data {'theta': 0.05, 'std_fraction': 0.2}, params "
        "{'theta': 0.05, 'std_fraction': 0.2, 'start': 'stationary'}"]
    with pytest.raises(DataError, match="not the centre"):
        upgrade_recorded(OctopusConfig, {"ou": {"theta": 0.05, "sigma": 0.15, "mu": 0.3}})


def test_an_old_params_file_with_benchmarks_loads_as_tasks(tmp_path, capsys):
    """The extra tasks' section was `benchmarks`: an old file still loads, with one line naming
    the new key; a file that has both keeps `tasks`."""
    from mlddpg.config.params import load_params

    old = tmp_path / "old.yaml"
    old.write_text("benchmarks:\n  - {name: pendulum, env: Pendulum-v1, size: 600, seeds: '0', steps: 100}\n")
    p = load_params(old)
    assert [(t.name, t.env, t.size) for t in p.tasks] == [("pendulum", "Pendulum-v1", 600)]
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "`benchmarks` is now `tasks`" in lines[0]
    new = tmp_path / "new.yaml"
    new.write_text("tasks: []\n")
    assert load_params(new).tasks == () and capsys.readouterr().err == ""
