"""`mlddpg tune` (mlddpg/build/tune_command.py): a tiny seeded search on the arm, its trials
members of batched runs on the validation reference; an interrupted search resumes to the same
trials and best trial; best.yaml trains the winner; bad spaces are one line and exit 2; the
validation references are disjoint from the evaluation's."""

import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from killing import Kill
from typer.testing import CliRunner

from mlddpg.build.tune_command import TuneRequest, rank_correlation, run_search, tune_search
from mlddpg.cli import app
from mlddpg.config.params import Params, load_params
from mlddpg.envs.make import make_task

runner = CliRunner()
SPACE = {"train.actor_lr": {"low": 1.0e-5, "high": 1.0e-3, "log": True},
         "train.tau": {"low": 0.0005, "high": 0.01},
         "network.bn_placement": {"choices": ["input", "fixed"]}}


def _params(tmp: Path, space=SPACE, **tune) -> Path:
    raw = {"train": {"steps": 300, "eval_interval": 100, "obs": "unrelated", "size": 3000,
                     "algo": "ddpg"},
           "report": {"final_steps": 200},
           "tune": {"trials": 5, "rounds": 2, "space": space} | tune}
    path = tmp / "params.yaml"
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    return path


def _search(params: Path, data: Path, out: Path, resume: bool = False, progress=None):
    s = tune_search(load_params(params), TuneRequest(data=data, out=out, resume=resume, params_file=params))
    return run_search(s, resume, progress)


@pytest.fixture(scope="module")
def search(arm_erd_file, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("tune")
    params = _params(tmp)
    r = runner.invoke(app, ["tune", "--params", str(params), "--data", str(arm_erd_file),
                            "--out", str(tmp / "search")])
    assert r.exit_code == 0, r.output
    return tmp, params


def test_a_search_scores_every_trial_on_the_validation_reference(search):
    """Five trials in two rounds (2, then 3): trials.csv holds each once with its values and its
    score, the mean raw return of its final-window evaluations (steps 200 and 300) on the
    validation reference; the trials' groups follow the graph's key."""
    tmp, _ = search
    rows = (tmp / "search/trials.csv").read_text().splitlines()
    assert rows[0] == "round,trial,train.actor_lr,train.tau,network.bn_placement,validation,score"
    table = [r.split(",") for r in rows[1:]]
    assert [(int(r[0]), int(r[1])) for r in table] == [(0, 0), (0, 1), (1, 2), (1, 3), (1, 4)]
    for r in table:
        curve = np.loadtxt(tmp / f"search/trials/t{r[1]}/curve.csv", delimiter=",", skiprows=1, ndmin=2)
        assert sorted(set(curve[:, 0])) == [200.0, 300.0]      # the final window only
        assert float(r[-1]) == float(r[-2]) == pytest.approx(curve[:, 2].mean(), rel=1e-7)
        run = json.loads((tmp / f"search/trials/t{r[1]}/run.json").read_text())
        assert run["train"]["actor_lr"] == pytest.approx(float(r[2]))
        assert run["network"].get("bn_placement", "input") == r[4]
        assert run["seeds"] == [1000 + int(r[1])]
    best = max(table, key=lambda r: float(r[-1]))
    assert f"Best: trial {best[1]} " in (tmp / "search/report.md").read_text()


def test_best_yaml_trains_the_winner(search, arm_erd_file):
    """best.yaml is the params file with the best trial's values written in: `mlddpg train
    --params best.yaml` trains with them and with everything else as before."""
    tmp, params = search
    best = yaml.safe_load((tmp / "search/best.yaml").read_text())
    rows = [r.split(",") for r in (tmp / "search/trials.csv").read_text().splitlines()[1:]]
    winner = max(rows, key=lambda r: float(r[-1]))
    assert best["train"]["actor_lr"] == pytest.approx(float(winner[2]))
    assert best["network"]["bn_placement"] == winner[4]
    assert best["report"] == {"final_steps": 200} and best["train"]["steps"] == 300
    r = runner.invoke(app, ["train", "--params", str(tmp / "search/best.yaml"), "--data", str(arm_erd_file),
                            "--seeds", "0", "--out", str(tmp / "winner")])
    assert r.exit_code == 0, r.output
    run = json.loads((tmp / "winner/run.json").read_text())
    assert run["train"]["actor_lr"] == pytest.approx(float(winner[2]))
    assert run["train"]["tau"] == pytest.approx(float(winner[3]))


def test_an_interrupted_search_resumes_to_the_same_trials(search, arm_erd_file, tmp_path):
    """Stopped as round 2 starts its groups, then resumed: the same trials.csv, byte for byte,
    as the uninterrupted search (no finished trial trained again)."""
    tmp, params = search

    def stop(line: str) -> None:
        if line.startswith("round 2/2, group 2"):
            raise Kill

    with pytest.raises(Kill):
        _search(params, arm_erd_file, tmp_path / "cut", progress=stop)
    assert not (tmp_path / "cut/trials.csv").exists()
    first = (tmp_path / "cut/trials/t0/run.json").stat().st_mtime_ns
    r = runner.invoke(app, ["tune", "--params", str(params), "--data", str(arm_erd_file),
                            "--out", str(tmp_path / "cut")])
    assert r.exit_code == 2 and "--resume continues it" in r.output, r.output
    _search(params, arm_erd_file, tmp_path / "cut", resume=True)
    assert (tmp_path / "cut/trials.csv").read_bytes() == (tmp / "search/trials.csv").read_bytes()
    assert (tmp_path / "cut/trials/t0/run.json").stat().st_mtime_ns == first


@pytest.mark.parametrize("space, says", [
    ({"train.nope": {"low": 1, "high": 2}}, "tune.space.train.nope: no such params key"),
    ({"train.tau": {"low": 0.01, "high": 0.001}}, "tune.space.train.tau: the range 0.01 .. 0.001 is empty"),
    ({"train.actor_lr": {"low": 0.0, "high": 0.001, "log": True}}, "a log range must lie above 0"),
    ({"network.bn_placement": {"choices": ["input", "sideways"]}}, "'sideways' is not a value it can take"),
    ({"train.tau": {"low": 0.5, "high": 2.0}}, "tune.space.train.tau: 2.0 is not a value it can take"),
    ({"train.tau": {"choices": []}}, "tune.space.train.tau.choices must be a non-empty list"),
])
def test_a_bad_space_is_one_line_and_exit_2(arm_erd_file, tmp_path, space, says):
    r = runner.invoke(app, ["tune", "--params", str(_params(tmp_path, space)), "--data", str(arm_erd_file),
                            "--out", str(tmp_path / "s")])
    assert r.exit_code == 2, r.output
    assert says in r.output and len(r.output.strip().splitlines()) == 1, r.output


def test_the_validation_references_are_not_the_evaluations():
    """The arm's validation targets are a sequence of their own; a Gymnasium env's validation
    resets with seeds none of the evaluation's episodes use."""
    p = Params()
    ev, val = make_task("arm2", p, "eval"), make_task("arm2", p, "validation")
    assert val.eval_references.shape == ev.eval_references.shape
    assert not np.isclose(val.eval_references, ev.eval_references).any()
    g = p.gym
    assert set(range(g.validation_seed, g.validation_seed + g.eval_episodes)).isdisjoint(
        range(g.eval_seed, g.eval_seed + g.eval_episodes))


def test_fqe_selection_scores_on_the_data_and_reports_its_agreement(arm_erd_file, tmp_path):
    """--select fqe: each trial is scored by fitted Q evaluation of its final policy on the ERD
    alone (its fqe.json's value), the validation return beside it, and report.md gives their
    rank correlation over the trials."""
    params = _params(tmp_path, trials=3, rounds=1)
    params.write_text(params.read_text() + "fqe:\n  steps: 300\n")
    r = runner.invoke(app, ["tune", "--params", str(params), "--data", str(arm_erd_file), "--select", "fqe",
                            "--out", str(tmp_path / "s")])
    assert r.exit_code == 0, r.output
    lines = (tmp_path / "s/trials.csv").read_text().splitlines()
    assert lines[0].endswith(",validation,fqe,score")
    rows = [line.split(",") for line in lines[1:]]
    for row in rows:
        doc = json.loads((tmp_path / f"s/trials/t{row[1]}/fqe.json").read_text())
        assert float(row[-1]) == float(row[-2]) == pytest.approx(doc["policies"][-1]["value_mean"], rel=1e-7)
    rho = rank_correlation([float(r[-2]) for r in rows], [float(r[-3]) for r in rows])
    text = (tmp_path / "s/report.md").read_text()
    assert f"over the 3 trials: {'n/a' if rho is None else f'{rho:.3f}'} (n = 3" in text


def test_rank_correlation_against_known_answers():
    assert rank_correlation([1, 2, 3, 4], [10, 20, 30, 40]) == pytest.approx(1.0)
    assert rank_correlation([1, 2, 3, 4], [4, 3, 2, 1]) == pytest.approx(-1.0)
    # ranks (1, 2.5, 2.5, 4) against (1, 2, 3, 4): r = 4.5 / sqrt(4.5 * 5)
    assert rank_correlation([1, 2, 2, 3], [1, 2, 3, 4]) == pytest.approx(4.5 / np.sqrt(4.5 * 5))
    assert rank_correlation([1, 2], [1, 2]) is None and rank_correlation([1, 1, 1], [1, 2, 3]) is None
