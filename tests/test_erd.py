import json
import zipfile

import numpy as np
import pytest

from mlddpg.common.errors import DataError
from mlddpg.config.params import Params
from mlddpg.data import collect, erd
from mlddpg.envs.arm2 import forward_kinematics


def test_shapes_and_dtypes(arm_erd):
    a = arm_erd.arrays
    assert a["obs_unrelated"].shape == (3000, 18) and a["obs_redundant"].shape == (3000, 24)
    assert a["next_obs_redundant"].dtype == np.float32
    assert a["state"].shape == (3000, 6) and a["action"].shape == (3000, 2)
    assert arm_erd.meta["episodes"] == 3
    np.testing.assert_array_equal(np.flatnonzero(a["truncated"]), [999, 1999, 2999])
    assert not a["terminated"].any()


def test_transitions_chain_within_episodes(arm_erd):
    a = arm_erd.arrays
    same = a["episode"][1:] == a["episode"][:-1]
    for key in ("obs_unrelated", "obs_redundant", "state"):
        nxt = a["next_" + key]
        np.testing.assert_array_equal(nxt[:-1][same], a[key][1:][same])
    # each episode starts at rest at theta = 0, with a zero action history
    starts = a["step"] == 0
    np.testing.assert_array_equal(a["state"][starts, :4], 0)
    np.testing.assert_array_equal(a["obs_redundant"][starts, 12:22], 0)
    # the redundant observation's newest action is the action that led to it
    np.testing.assert_allclose(a["next_obs_redundant"][:, 12:14], a["action"], atol=1e-6)


def test_reward_consistent_with_states(arm_erd):
    a = arm_erd.arrays
    tip = forward_kinematics(a["next_state"][:, :2])
    d = np.linalg.norm(tip - a["state"][:, 4:], axis=1)
    expected = -(d + 0.05 * np.linalg.norm(a["next_state"][:, 2:4], axis=1))
    np.testing.assert_allclose(a["reward"], expected, atol=1e-9)


def test_exploration_covers_about_one_radian(arm_erd):
    # docs/plants.md: the default OU settings explore about +-1 rad per joint
    theta = np.abs(arm_erd.arrays["state"][:, :2])
    assert np.all(theta.max(axis=0) > 0.7) and np.all(theta.max(axis=0) < np.pi / 2)
    assert np.all(np.percentile(theta, 95, axis=0) > 0.5)
    u = arm_erd.arrays["action"]
    assert np.abs(u).max() <= 1.0
    np.testing.assert_allclose(arm_erd.action_std, u.std(0))


def test_round_trip(arm_erd, arm_erd_file):
    back = erd.load(arm_erd_file)
    assert back.meta == json.loads(json.dumps(arm_erd.meta))
    for k, v in arm_erd.arrays.items():
        np.testing.assert_array_equal(back.arrays[k], v)
        assert back.arrays[k].dtype == v.dtype
    assert back.meta["env_params"]["gear"] == [24.5, 12.25]
    assert back.meta["mlddpg_version"]


def test_prefix_nesting(arm_erd):
    small = collect.collect(Params(), "arm2", 1500, seed=0)
    for k, v in small.arrays.items():
        np.testing.assert_array_equal(v[:1499], arm_erd.arrays[k][:1499], err_msg=k)
    assert small.arrays["truncated"][-1]
    pre = arm_erd.prefix(1500)
    assert pre.size == 1500 and pre.meta["prefix_of"] == 3000
    np.testing.assert_allclose(pre.action_std, arm_erd.arrays["action"][:1500].std(0))
    other = collect.collect(Params(), "arm2", 1500, seed=1)
    assert not np.allclose(other.arrays["action"], small.arrays["action"])
    with pytest.raises(DataError, match="out of range"):
        arm_erd.prefix(3001)


def test_save_is_byte_deterministic(tmp_path):
    a = collect.collect(Params(), "arm2", 500, seed=2)
    b = collect.collect(Params(), "arm2", 500, seed=2)
    erd.save(a, tmp_path / "a.npz")
    erd.save(b, tmp_path / "b.npz")
    assert (tmp_path / "a.npz").read_bytes() == (tmp_path / "b.npz").read_bytes()
    assert not list(tmp_path.glob(".*.tmp"))


def test_truncated_file(arm_erd_file, tmp_path):
    bad = tmp_path / "cut.npz"
    data = arm_erd_file.read_bytes()
    bad.write_bytes(data[: len(data) // 2])
    with pytest.raises(DataError, match=r"cut\.npz: unreadable ERD"):
        erd.load(bad)


def test_foreign_npz(tmp_path):
    f = tmp_path / "foreign.npz"
    np.savez(f, x=np.zeros(3))
    with pytest.raises(DataError, match="not an mlddpg ERD"):
        erd.load(f)
    t = tmp_path / "text.npz"
    t.write_text("hello")
    with pytest.raises(DataError, match="text.npz"):
        erd.load(t)
    with pytest.raises(DataError, match="not found"):
        erd.load(tmp_path / "missing.npz")


def _rewrite(src, dst, **changes):
    with np.load(src) as z:
        arrays = {k: z[k] for k in z.files}
    arrays.update(changes)
    np.savez(dst, **arrays)


def test_validation_names_the_problem(arm_erd_file, tmp_path):
    with np.load(arm_erd_file) as z:
        reward, obs = z["reward"].copy(), z["obs_unrelated"].copy()
    reward[5] = np.nan
    _rewrite(arm_erd_file, tmp_path / "nan.npz", reward=reward)
    with pytest.raises(DataError, match="reward row 5 is nan"):
        erd.load(tmp_path / "nan.npz")
    _rewrite(arm_erd_file, tmp_path / "shape.npz", obs_unrelated=obs[:, :10])
    with pytest.raises(DataError, match="'obs_unrelated' has shape"):
        erd.load(tmp_path / "shape.npz")
    _rewrite(arm_erd_file, tmp_path / "dtype.npz", obs_unrelated=obs.astype(np.float64))
    with pytest.raises(DataError, match="dtype float64"):
        erd.load(tmp_path / "dtype.npz")
    with zipfile.ZipFile(arm_erd_file) as z:
        assert "meta.npy" in z.namelist()
