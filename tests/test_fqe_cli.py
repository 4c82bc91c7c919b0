"""`mlddpg train --snapshot-interval` and `mlddpg fqe` (mlddpg/evaluate/fqe_run.py) on real runs:
an offline run, an online run and a Minari dataset that names no env; bad input in one line."""

import json
import shutil
import warnings

import gymnasium as gym
import numpy as np
import pytest
import torch
from typer.testing import CliRunner

from mlddpg.cli import app
from mlddpg.data import erd

runner = CliRunner()


def _ok(args):
    r = runner.invoke(app, args)
    assert r.exit_code == 0, r.output
    return r


def _refused(args, *words):
    r = runner.invoke(app, args)
    assert r.exit_code == 2, r.output
    assert len(r.stderr.strip().splitlines()) == 1, r.stderr
    for w in words:
        assert w in r.stderr, r.stderr
    return r


@pytest.fixture(scope="module")
def snap_run(arm_erd_file, params_file, tmp_path_factory):
    out = tmp_path_factory.mktemp("fqe") / "run"
    _ok(["train", "--algo", "ddpg", "--data", str(arm_erd_file), "--size", "3000", "--seeds", "0-1",
         "--steps", "100", "--eval-interval", "50", "--snapshot-interval", "50", "--out", str(out),
         "--params", str(params_file)])
    return out


def test_snapshots_are_the_policy_at_their_step(snap_run):
    assert sorted(p.name for p in (snap_run / "policies").iterdir()) == ["step-100.pt", "step-50.pt"]
    last = torch.load(snap_run / "policies" / "step-100.pt", weights_only=False)
    final = torch.load(snap_run / "policy.pt", weights_only=False)
    assert last["step"] == 100 and "step" not in final
    for name, t in final["actor"].items():
        assert torch.equal(t, last["actor"][name]), name
    early = torch.load(snap_run / "policies" / "step-50.pt", weights_only=False)
    assert not torch.equal(early["actor"]["out.weight"], final["actor"]["out.weight"])


def test_fqe_estimates_every_snapshot_from_the_data_s_episode_starts(snap_run, params_file, tmp_path):
    r = _ok(["fqe", str(snap_run), "--steps", "30", "--truth-episodes", "2", "--out", str(tmp_path),
             "--params", str(params_file)])
    # 30 regression steps do not converge: fqe.json records it and the command says so
    assert "warning: FQE of " in r.stderr and "had not converged" in r.stderr
    text = (tmp_path / "fqe.json").read_text()
    assert "NaN" not in text and "Infinity" not in text
    doc = json.loads(text)
    assert doc["discounted"] is True and doc["gamma"] == 0.99
    # the last snapshot is the final policy: judged once
    assert [p["name"] for p in doc["policies"]] == ["step-50", "step-100"]
    conv = doc["data"][0].pop("convergence")
    assert doc["data"] == [{"path": doc["data"][0]["path"], "seeds": [0, 1], "transitions": 3000,
                            "episode_starts": 3}]
    assert conv["window"] == 15 and conv["samples"] == [1, 1]
    assert not conv["converged"] and doc["converged"] is False
    for p in doc["policies"]:
        for s in p["seeds"]:
            assert s["ci_low"] <= s["value"] <= s["ci_high"]
            assert s["truth"] < 0      # the arm's rewards are negative
    assert doc["comparison"]["members"] == 4
    assert doc["policies"][0]["seeds"][0]["final_loss"] is None  # 30 steps: Q' never refreshed


def test_fqe_refuses_bad_input_in_one_line(snap_run, arm_erd_file, params_file, tmp_path):
    p = ["--params", str(params_file)]
    (tmp_path / "empty").mkdir()
    _refused(["fqe", str(tmp_path / "empty"), *p], "no snapshots", "no final policy")
    other = tmp_path / "other.yaml"
    other.write_text("arm2:\n  gear: [10.0, 5.0]\n")
    _ok(["collect", "--env", "arm2", "--size", "1000", "--out", str(tmp_path / "o.npz"),
         "--params", str(other)])
    _refused(["fqe", str(snap_run), "--data", str(tmp_path / "o.npz"), "--steps", "5", *p],
             "another plant", "gear")
    # a snapshot of other widths (o_redundant's 18 + 6 x 2 + 5 x 2 inputs) among o_unrelated's
    wide = tmp_path / "wide"
    _ok(["train", "--algo", "ddpg", "--obs", "redundant", "--data", str(arm_erd_file), "--size",
         "3000", "--seeds", "0-1", "--steps", "20", "--eval-interval", "20", "--out", str(wide), *p])
    mixed = tmp_path / "mixed"
    shutil.copytree(snap_run, mixed)
    shutil.copy(wide / "policy.pt", mixed / "policies" / "step-75.pt")
    _refused(["fqe", str(mixed), "--steps", "5", *p], "other widths")
    _refused(["fqe", str(snap_run), "--steps", "0", *p], "--steps")


def test_fqe_on_an_online_run_judges_each_seed_on_its_own_data(params_file, tmp_path):
    out = tmp_path / "online"
    _ok(["train", "--online", "--algo", "ddpg", "--seeds", "0-1", "--steps", "40", "--warmup", "100",
         "--eval-interval", "20", "--snapshot-interval", "20", "--out", str(out),
         "--params", str(params_file)])
    _ok(["fqe", str(out), "--steps", "10", "--truth-episodes", "1", "--params", str(params_file)])
    doc = json.loads((out / "fqe.json").read_text())
    assert [d["seeds"] for d in doc["data"]] == [[0], [1]]
    assert [d["path"] for d in doc["data"]] == [str(out / "data-s0.npz"), str(out / "data-s1.npz")]
    assert all(d["transitions"] == 140 for d in doc["data"])
    assert [p["name"] for p in doc["policies"]] == ["step-20", "step-40"]


@pytest.mark.slow
def test_fqe_on_a_minari_dataset_without_an_env_gives_estimates_only(params_file, tmp_path, monkeypatch):
    import minari
    from minari.data_collector import EpisodeBuffer

    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path / "minari"))
    (tmp_path / "minari").mkdir()
    rng = np.random.default_rng(0)
    eps = [EpisodeBuffer(id=i, observations=rng.normal(size=(51, 3)).astype(np.float32),
                         actions=rng.uniform(-2, 2, (50, 1)).astype(np.float32),
                         rewards=rng.normal(size=50).tolist(), terminations=[False] * 49 + [True],
                         truncations=[False] * 50) for i in range(6)]
    with warnings.catch_warnings():  # Minari's advice on such a dataset (no env, no eval env)
        warnings.simplefilter("ignore", UserWarning)
        minari.create_dataset_from_buffers("me/fqe-noenv-v0", eps, observation_space=gym.spaces.Box(
            -np.inf, np.inf, (3,), np.float32), action_space=gym.spaces.Box(-2, 2, (1,), np.float32),
            algorithm_name="test", author="t", author_email="t", code_permalink="t", description="t")
    p = ["--params", str(params_file)]
    _ok(["collect", "--minari", "me/fqe-noenv-v0", "--out", str(tmp_path / "a.npz"), *p])
    assert erd.load(tmp_path / "a.npz").meta["evaluation"] is False
    run = tmp_path / "runs" / "run"
    _ok(["train", "--algo", "ddpg", "--data", str(tmp_path / "a.npz"), "--size", "300", "--seeds", "0",
         "--steps", "30", "--snapshot-interval", "10", "--out", str(run), *p])
    _ok(["report", "--runs", str(tmp_path / "runs"), "--out", str(tmp_path / "r0"), "--no-probe", *p])
    assert "not judged by `mlddpg fqe RUN` either: " + str(run) in (tmp_path / "r0" / "report.md").read_text()
    _ok(["fqe", str(run), "--steps", "10", *p])
    doc = json.loads((run / "fqe.json").read_text())
    assert doc["truth"] is None and doc["comparison"] is None
    assert doc["data"][0]["episode_starts"] == 6
    assert len(doc["policies"]) == 3 and all(p["seeds"][0]["value"] is not None for p in doc["policies"])
    # the report judges the run by its FQE estimate alone
    _ok(["report", "--runs", str(tmp_path / "runs"), "--out", str(tmp_path / "r"), "--no-probe", *p])
    text = (tmp_path / "r" / "report.md").read_text()
    row = next(line for line in text.splitlines() if line.startswith(f"| {run} |"))
    assert "no plant to run" in row and row.endswith("| no (FQE only) |")
    final = json.loads((tmp_path / "r" / "metrics.json").read_text())["fqe"][str(run)]
    assert final["final_value"] == doc["policies"][-1]["value_mean"] and final["comparison"] is None


def test_bad_counts_are_refused_by_the_config_naming_the_option(snap_run):
    """`mlddpg fqe` checks nothing itself: the FQE config does, and its line names the option."""
    _refused(["fqe", str(snap_run), "--steps", "0"], "--steps must be > 0, got 0")
    _refused(["fqe", str(snap_run), "--truth-episodes", "-1"], "--truth-episodes must be >= 0, got -1")
