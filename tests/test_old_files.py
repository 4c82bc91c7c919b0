"""Files written before the move into subpackages (tests/fixtures/main-0c57726: an ERD, a model,
a run folder with run.json, curve.csv, policy.pt and checkpoint.pt) load as before: no module
path leaks into a file format, and they mean the same numbers."""

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import torch
from typer.testing import CliRunner

from mlddpg.cli import app
from mlddpg.data import erd
from mlddpg.learn import pretrain
from mlddpg.learn.policy_file import load_policy
from mlddpg.runs.curve import CURVE_COLUMNS, read_curve
from mlddpg.runs.spec import read_run_json

OLD = Path(__file__).parent / "fixtures" / "main-0c57726"
TRAIN = ["train", "--algo", "mlddpg", "--data", "erd-arm2.npz", "--obs", "unrelated", "--size", "200",
         "--seeds", "0-1", "--steps", "40", "--eval-interval", "20", "--checkpoint-interval", "20",
         "--model", "model.pt", "--params", "params.yaml"]


@pytest.fixture
def old(tmp_path, monkeypatch):
    shutil.copytree(OLD, tmp_path / "old")
    monkeypatch.chdir(tmp_path / "old")
    return tmp_path / "old"


def test_old_erd_model_run_json_and_curve_load():
    data = erd.load(OLD / "erd-arm2.npz")
    assert data.size == 200 and data.meta["env"] == "arm2" and data.meta["seed"] == 0
    assert data.obs("unrelated")[0].shape == (200, 18) and data.obs("redundant")[0].shape == (200, 24)
    blob = pretrain.load(OLD / "model.pt")
    assert blob["seeds"] == [0, 1] and blob["objective"] == "predictive" and blob["obs_dim"] == 18
    info = read_run_json(OLD / "run-mlddpg" / "run.json")
    assert info["status"] == "complete" and info["steps"] == 40 and info["algo"] == "mlddpg"
    steps, seeds, cols = read_curve(OLD / "run-mlddpg" / "curve.csv")
    assert list(steps) == [20, 40] and seeds == [0, 1] and set(cols) == set(CURVE_COLUMNS)
    assert np.all(np.isfinite(cols["return"]))


def test_old_policy_evaluates_to_the_same_numbers(old):
    pol = load_policy(old / "run-mlddpg")
    assert pol.seeds == (0, 1) or list(pol.seeds) == [0, 1]
    r = CliRunner().invoke(app, ["eval", "run-mlddpg", "--no-record", "--out", "ev", "--params",
                                 "params.yaml"])
    assert r.exit_code == 0, r.output
    got, want = (json.loads(Path(p).read_text()) for p in ("ev/eval.json", "eval-expected.json"))
    assert got["mean_return"] == pytest.approx(want["mean_return"], rel=1e-6)
    assert [s["return"] for s in got["seeds"]] == pytest.approx([s["return"] for s in want["seeds"]],
                                                                rel=1e-6)


def test_old_checkpoint_resumes_and_a_new_run_matches_the_old_one(old):
    """The old checkpoint resumes (its step is the run's last: nothing left to learn, the same
    final weights) once the resume accepts that it records no code hash, and the same run
    trained from scratch now gives the old curve."""
    before = torch.load(old / "run-mlddpg" / "policy.pt", weights_only=True)
    r = CliRunner().invoke(app, TRAIN + ["--out", "run-mlddpg", "--resume"])
    assert r.exit_code == 2 and "code it did not record" in r.stderr, r.output  # no code hash
    r = CliRunner().invoke(app, TRAIN + ["--out", "run-mlddpg", "--resume", "--allow-code-change"])
    assert r.exit_code == 0, r.output
    after = torch.load(old / "run-mlddpg" / "policy.pt", weights_only=True)
    for net in ("actor", "critic"):
        for k, v in before[net].items():
            assert torch.equal(v, after[net][k]), (net, k)
    r = CliRunner().invoke(app, TRAIN + ["--out", "again"])
    assert r.exit_code == 0, r.output
    _, _, new = read_curve(old / "again" / "curve.csv")
    _, _, was = read_curve(OLD / "run-mlddpg" / "curve.csv")
    for c in CURVE_COLUMNS:
        np.testing.assert_allclose(new[c], was[c], rtol=1e-5, atol=1e-7, err_msg=c)
