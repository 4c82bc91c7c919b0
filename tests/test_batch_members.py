"""`mlddpg train --members FILE` (mlddpg/build/members_run.py): a batch of members, each with its
own seed, ERD prefix and values, learns member by member what a run of that member's seed learns
alone, bit for bit (eager): beside batch mates on other prefixes and values, in a batch of 3 and
of 7, and a single seed as in any batch (the one-output layer's K = 1 path, learn/nets.py
``Linear``). Each cell's run folder is a run as `mlddpg train --seeds` writes it; an interrupted
batch resumes to the same bits; bad input is one line and exit 2."""

import dataclasses
import json
from pathlib import Path

import pytest
import torch
from killing import Kill, kill_after
from typer.testing import CliRunner

from mlddpg.build.members_run import members_built, train_batch
from mlddpg.cli import app
from mlddpg.config.params import Params
from mlddpg.learn.trainer import Resume
from mlddpg.runs.folders import load_runs

runner = CliRunner()
BASE = ["--steps", "200", "--eval-interval", "100", "--obs", "unrelated"]


def _cli(args: list[str]) -> str:
    r = runner.invoke(app, ["train", *BASE, *args])
    assert r.exit_code == 0, r.output
    return r.output


def _members(path: Path, rows: list[str]) -> Path:
    path.write_text("".join(f"- {{{row}}}\n" for row in rows))
    return path


def _four(folder: Path) -> list[str]:
    """Two default members on the 2,000-transition prefix (cell a), two on the whole 3,000,
    one of them with its own tau (cells b and c)."""
    return [f"seed: 0, size: 2000, out: {folder}/a", f"seed: 1, size: 2000, out: {folder}/a",
            f"seed: 0, size: 3000, out: {folder}/b", f"seed: 1, size: 3000, tau: 0.01, out: {folder}/c"]


def _weights(run: Path) -> dict:
    blob = torch.load(run / "policy.pt", weights_only=False)
    return {f"{net}.{k}": v for net in ("actor", "critic") for k, v in blob[net].items()}


def _same_run(a: Path, b: Path) -> None:
    assert (a / "curve.csv").read_bytes() == (b / "curve.csv").read_bytes()
    wa, wb = _weights(a), _weights(b)
    assert wa.keys() == wb.keys() and all(torch.equal(wa[k], wb[k]) for k in wa)
    ja, jb = (json.loads((r / "run.json").read_text()) for r in (a, b))
    assert {k for k in ja.keys() | jb.keys() if ja.get(k) != jb.get(k)} == {"batch"}


@pytest.fixture(scope="module")
def mixed(arm_erd_file, params_file, tmp_path_factory):
    """The four members of ``_four`` as one batch, and each cell's seeds alone."""
    tmp = tmp_path_factory.mktemp("mixed")
    file = _members(tmp / "members.yaml", _four(tmp / "runs"))
    common = ["--params", str(params_file), "--data", str(arm_erd_file), "--algo", "ddpg"]
    _cli([*common, "--members", str(file)])
    _cli([*common, "--seeds", "0,1", "--size", "2000", "--out", str(tmp / "solo/a")])
    _cli([*common, "--seeds", "0", "--size", "3000", "--out", str(tmp / "solo/b")])
    _cli([*common, "--seeds", "1", "--size", "3000", "--tau", "0.01", "--out", str(tmp / "solo/c")])
    return tmp


def test_each_cell_is_what_its_seeds_learn_alone(mixed):
    """Member by member, a batch on two prefixes with two values of tau learns what each cell's
    seeds learn alone: the same curve.csv bytes, the same weights, the same run.json but for the
    batch it came from; the batch folder (hidden) keeps the checkpoint and every member."""
    for cell in "abc":
        _same_run(mixed / "runs" / cell, mixed / "solo" / cell)
    batch = json.loads((mixed / "runs/.batch-members/run.json").read_text())
    assert [(m["seed"], m["size"], m.get("tau")) for m in batch["members"]] == [
        (0, 2000, None), (1, 2000, None), (0, 3000, None), (1, 3000, 0.01)]
    cell = json.loads((mixed / "runs/c/run.json").read_text())
    assert cell["batch"]["members"] == [3] and cell["train"]["tau"] == 0.01 and cell["size"] == 3000
    pol = torch.load(mixed / "runs/a/policy.pt", weights_only=False)
    solo = torch.load(mixed / "solo/a/policy.pt", weights_only=False)
    assert pol["action_mean"] == solo["action_mean"] and pol["action_std"] == solo["action_std"]


def test_the_report_pairs_the_cells_as_it_pairs_runs(arm_erd_file, params_file, tmp_path):
    """DDPG and ML-DDPG each as one batch over the prefixes 2,000 and 3,000 (seeds 0 and 1):
    `mlddpg report` reads the four cells (the batch folders are hidden) and pairs ML-DDPG with
    DDPG on each prefix, seed by seed, as it pairs runs trained one cell at a time."""
    common = ["--params", str(params_file), "--data", str(arm_erd_file)]
    for size in (2000, 3000):
        r = runner.invoke(app, ["pretrain", *common, "--obs", "unrelated", "--size", str(size),
                                "--seeds", "0,1", "--steps", "200",
                                "--out", str(tmp_path / f"models/m{size}.pt")])
        assert r.exit_code == 0, r.output
    for algo in ("ddpg", "mlddpg"):
        rows = [f"seed: {s}, size: {n}, out: {tmp_path}/runs/{algo}-{n}"
                for n in (2000, 3000) for s in (0, 1)]
        params = tmp_path / f"{algo}.yaml"
        params.write_text(f"train:\n  model: {tmp_path}/models/m{{size}}.pt\n")
        _cli(["--params", str(params), "--data", str(arm_erd_file), "--algo", algo,
              "--members", str(_members(tmp_path / f"{algo}.yaml.members", rows))])
    assert sorted(r.path.name for r in load_runs(tmp_path / "runs")) == [
        "ddpg-2000", "ddpg-3000", "mlddpg-2000", "mlddpg-3000"]
    r = runner.invoke(app, ["report", "--runs", str(tmp_path / "runs"), "--out", str(tmp_path / "report"),
                            "--no-probe", "--final-steps", "100", "--params", str(params_file)])
    assert r.exit_code == 0, r.output
    m = json.loads((tmp_path / "report/metrics.json").read_text())["arm2"]["unrelated"]
    for size in ("2000", "3000"):
        assert m[size]["paired"]["n_pairs"] == 2
        ml, dd = m[size]["mlddpg"]["per_seed"], m[size]["ddpg"]["per_seed"]
        assert m[size]["paired"]["raw_final_return"]["values"] == pytest.approx(
            [a - b for a, b in zip(ml["raw_final_return"], dd["raw_final_return"])])


@pytest.mark.parametrize("algo", ["mlddpg-random", "ddpg --learner td3"])
def test_a_member_learns_the_same_in_a_batch_of_3_and_of_7(arm_erd_file, params_file, tmp_path, algo):
    """Seeds 0-2 with their own values beside four more members with others: each of the three
    ends with the same curve and weights as in the batch of three."""
    common = ["--params", str(params_file), "--data", str(arm_erd_file), "--size", "3000",
              "--algo", *algo.split()]
    own = ["seed: 0", "seed: 1, tau: 0.01", "seed: 2, actor_lr: 3.0e-4, critic_lr: 2.0e-3"]
    more = ["seed: 3, tau: 0.02", "seed: 4", "seed: 5, critic_l2: 0.01", "seed: 6, saturation_weight: 10"]
    for k, rows in ((3, own), (7, own + more)):
        rows = [f"{r}, out: {tmp_path}/k{k}/m{i}" for i, r in enumerate(rows)]
        _cli([*common, "--members", str(_members(tmp_path / f"m{k}.yaml", rows))])
    for i in range(3):
        a, b = tmp_path / f"k3/m{i}", tmp_path / f"k7/m{i}"
        assert (a / "curve.csv").read_bytes() == (b / "curve.csv").read_bytes()
        wa, wb = _weights(a), _weights(b)
        assert all(torch.equal(wa[k], wb[k]) for k in wa)


def test_default_members_are_the_seeds_run_and_one_seed_is_as_in_a_batch(arm_erd_file, params_file,
                                                                          tmp_path):
    """K default members give what --seeds gives for those seeds; --seeds 0 alone gives seed 0's
    rows of --seeds 0-2 (the Q head's one-output layer at K = 1, learn/nets.py)."""
    common = ["--params", str(params_file), "--data", str(arm_erd_file), "--size", "3000", "--algo", "ddpg"]
    _cli([*common, "--members", str(_members(tmp_path / "m.yaml", [f"seed: {s}, out: {tmp_path}/members"
                                                                  for s in range(3)]))])
    _cli([*common, "--seeds", "0-2", "--out", str(tmp_path / "seeds")])
    _same_run(tmp_path / "members", tmp_path / "seeds")
    _cli([*common, "--seeds", "0", "--out", str(tmp_path / "one")])
    rows = (tmp_path / "seeds/curve.csv").read_text().splitlines()
    assert (tmp_path / "one/curve.csv").read_text().splitlines() == \
        [rows[0]] + [r for r in rows[1:] if r.split(",")[1] == "0"]


def test_an_interrupted_batch_resumes_to_the_same_bits(arm_erd_file, tmp_path, mixed):
    """Killed after 150 of 200 steps (a checkpoint at 100), no cell is written; --resume then
    ends with the cells of the uninterrupted batch, byte for byte."""
    p = Params()
    file = _members(tmp_path / "members.yaml", _four(tmp_path / "runs"))
    d = dataclasses.replace(p.train_defaults, algo="ddpg", obs="unrelated")
    c = dataclasses.replace(p.train, steps=200, eval_interval=100, checkpoint_interval=100)
    b = members_built(p, d, c, file, Path(arm_erd_file), None, None, False)
    with pytest.raises(Kill):
        train_batch(b, Resume(), progress=kill_after(150))
    assert (tmp_path / "runs/.batch-members/checkpoint.pt").exists()
    assert not any((tmp_path / "runs" / cell / "run.json").exists() for cell in "abc")
    train_batch(members_built(p, d, c, file, Path(arm_erd_file), None, None, False), Resume(resume=True))
    for cell in "abc":
        assert (tmp_path / "runs" / cell / "curve.csv").read_bytes() == \
            (mixed / "runs" / cell / "curve.csv").read_bytes()
        wa, wb = _weights(tmp_path / "runs" / cell), _weights(mixed / "runs" / cell)
        assert all(torch.equal(wa[k], wb[k]) for k in wa)


S = ["--size", "3000"]


@pytest.mark.parametrize("rows, extra, says", [
    (["seed: 0, size: 5000"], [], "size 5000 is larger than the ERD"),
    (["seed: 0"], [], "has no size; the default 30000 is larger than the ERD"),
    (["seed: 0, hidden: 50"], S, "network.hidden is shared by every member"),
    (["seed: 0, colour: red"], S, "colour"),
    (["seed: 0, tau: -1"], S, "tau"),
    (["seed: 0, out: x", "seed: 1, tau: 0.01, out: x"], S, "give each its own `out`"),
    (["seed: 0, out: x", "seed: 0, out: x"], S, "both seed 0"),
    (["seed: 0, out: x"], [*S, "--out", "x"], "is a member's run folder"),
    (["seed: 0"], [*S, "--seeds", "0-1"], "no --seeds"),
])
def test_bad_members_are_one_line_and_exit_2(arm_erd_file, params_file, tmp_path, rows, extra, says):
    file = _members(tmp_path / "m.yaml", [r.replace("out: x", f"out: {tmp_path}/x") for r in rows])
    extra = [str(tmp_path / a) if a == "x" else a for a in extra]
    r = runner.invoke(app, ["train", *BASE, "--params", str(params_file), "--data", str(arm_erd_file),
                            "--algo", "ddpg", "--members", str(file), *extra])
    assert r.exit_code == 2, r.output
    assert says in r.output and len(r.output.strip().splitlines()) == 1, r.output
