"""The DVC pipeline on tiny params: it builds the report, caches every stage and reruns only
what a changed parameter feeds."""

import json
import shutil
import subprocess
from pathlib import Path

import pytest
import yaml
from tinyrepo import BIN, env_of, repro


def _set(repo: Path, section: str, key: str, value) -> None:
    p = repo / "params.yaml"
    params = yaml.safe_load(p.read_text())
    params[section][key] = value
    p.write_text(yaml.safe_dump(params, sort_keys=False))


def _stale(repo: Path) -> set[str]:
    """The stages `dvc status` finds out of date (their own params or deps changed)."""
    r = subprocess.run([str(BIN / "dvc"), "status", "--json"], cwd=repo, env=env_of(repo),
                       capture_output=True, text=True, check=True)
    return set(json.loads(r.stdout))


def metrics_of(repo: Path) -> dict:
    return json.loads((repo / "data/report/metrics.json").read_text())


@pytest.mark.slow
@pytest.mark.xdist_group("tiny-pipeline")  # one worker builds the shared tiny pipeline once
@pytest.mark.skipif(shutil.which("dvc", path=str(BIN)) is None, reason="dvc is in the dev extra")
def test_dvc_repro_caches_and_reruns_only_dependants(tiny_repro, tmp_path):
    """(The tiny pipeline's first `dvc repro` is the session fixture ``tiny_repro``; this test
    goes on in a copy.)"""
    repo = tmp_path / "repo"
    shutil.copytree(tiny_repro.path, repo, symlinks=True)
    ran = tiny_repro.ran
    arm, octo = "arm2-unrelated-1000", "octopus-redundant-200"
    training = {f"ddpg@{arm}", f"mlddpg@{arm}", f"eval@{arm}-ddpg", f"eval@{arm}-mlddpg",
                f"octopus-ddpg@{octo}", f"octopus-mlddpg@{octo}", f"octopus-eval@{octo}-ddpg",
                f"octopus-eval@{octo}-mlddpg", "report"}
    bench = {f"bench-eval@bench0-{obs}-{algo}" for obs in ("unrelated", "redundant")
             for algo in ("ddpg", "mlddpg")}
    bench |= {f"bench-{algo}@bench0-{obs}" for obs in ("unrelated", "redundant")
              for algo in ("ddpg", "mlddpg")}
    bench |= {"bench-collect@0"} | {f"bench-pretrain@bench0-{obs}" for obs in ("unrelated", "redundant")}
    repr_training = {"repr-mlddpg@unrelated-reward", "repr-random@unrelated",
                     "repr-eval@unrelated-reward", "repr-report", "repr-aux@unrelated-predictive",
                     "repr-aux-eval@unrelated-predictive"}
    bench |= repr_training | {"repr-pretrain@unrelated-reward"}
    online = {f"{stage}@run0-unrelated-{algo}" for stage in ("online", "online-replay")
              for algo in ("ddpg", "mlddpg")}
    fqe = {f"fqe-{algo}@unrelated" for algo in ("ddpg", "mlddpg")} | {
        f"fqe@unrelated-{algo}" for algo in ("ddpg", "mlddpg")} | {
        f"fqe-bench@bench0-{obs}-{algo}" for obs in ("unrelated", "redundant") for algo in ("ddpg", "mlddpg")}
    learners = {f"study-train@unrelated-td3bc-cell{i}" for i in range(2)}
    learners |= {"study-bench@bench0-unrelated-td3bc-cell0", "study-report"}
    every = training | bench | online | fqe | learners | {
        "collect@arm2", f"pretrain@{arm}", "octopus-collect", f"octopus-pretrain@{octo}"}
    assert ran == every
    # the FQE study: snapshots every 50 steps of 100, each judged with the final policy
    assert sorted(p.name for p in (repo / f"data/fqe/runs/{arm}-mlddpg/policies").iterdir()) == [
        "step-100.pt", "step-50.pt"]
    study = json.loads((repo / f"data/fqe/{arm}-mlddpg/fqe.json").read_text())
    assert [p["name"] for p in study["policies"]] == ["step-50", "step-100"]
    assert study["comparison"]["members"] == 4
    assert len(metrics_of(repo)["fqe"]) == 6 and "## Fitted Q evaluation" in (
        repo / "data/report/report.md").read_text()
    assert "## Online learning" in (repo / "data/report/report.md").read_text()
    assert set(metrics_of(repo)["online"]["arm2"]["unrelated"]["paired"]) == {
        "online/mlddpg - online/ddpg", "online/ddpg - replay/ddpg", "online/mlddpg - replay/mlddpg"}
    assert "| Pendulum-v1 | redundant | 0.6K | ML-DDPG | 1 |" in (repo / "data/report/report.md").read_text()
    metrics = json.loads((repo / "data/report/metrics.json").read_text())
    cell = metrics["arm2"]["unrelated"]["1000"]
    assert set(cell) == {"ddpg", "mlddpg", "paired"} and cell["mlddpg"]["n_seeds"] == 2
    assert metrics["octopus"]["redundant"]["200"]["ddpg"]["n_seeds"] == 1
    gen = json.loads((repo / f"data/eval/{octo}-mlddpg/eval.json").read_text())["generalisation"]
    assert gen["random_actions"] == 20 and gen["seeds"][0]["steps"] <= 70
    assert "| arm2 | unrelated | 1K | ML-DDPG | 2 |" in (repo / "data/report/report.md").read_text()
    # the recording and its PNG in data/recordings, which no stage reads; the .rrd is no DVC
    # output (its bytes differ on every write), so dvc.lock names none
    assert (repo / "data/recordings/arm2-unrelated-1000-mlddpg.rrd").stat().st_size > 0
    assert (repo / "data/recordings/arm2-unrelated-1000-mlddpg.png").read_bytes()[:4] == b"\x89PNG"
    lock = yaml.safe_load((repo / "dvc.lock").read_text())["stages"]
    recorded = [o["path"] for body in lock.values() for o in body.get("outs", []) + body.get("deps", [])]
    assert "data/recordings/arm2-unrelated-1000-mlddpg.png" in recorded
    assert not [p for p in recorded if p.endswith(".rrd")]

    # Python's and numba's caches beside the code (numba writes one when the octopus first
    # runs from a checkout) are no code change: nothing reruns
    cache = repo / "mlddpg" / "envs" / "__pycache__"
    cache.mkdir(exist_ok=True)
    for name in ("octopus._passive-127.py311.nbi", "octopus._passive-127.py311.1.nbc",
                 "arm2.cpython-311.pyc"):
        (cache / name).write_bytes(b"cache")
    # nor is another session's timing of a run (timing.json, .dvcignore'd), although the report
    # stages depend on the whole data/runs folder
    timing = repo / f"data/runs/{arm}-ddpg/timing.json"
    assert "wall_seconds_last_session" in timing.read_text()
    timing.write_text('{"wall_seconds_last_session": 1e9}\n')
    ran, skipped = repro(repo)
    assert ran == set() and skipped == every

    # a learning parameter: every stage that trains is out of date, nothing else (the
    # evaluations and reports follow when they rerun: DVC's own rule, not rerun here)
    before = (repo / "params.yaml").read_text()
    _set(repo, "train", "actor_lr", 2e-4)
    trains = {s for s in training | bench | online | learners | repr_training | fqe
              if s.split("@")[0] in ("ddpg", "mlddpg", "octopus-ddpg", "octopus-mlddpg", "bench-ddpg",
                                     "bench-mlddpg", "repr-mlddpg", "repr-random", "repr-aux", "online",
                                     "online-replay", "fqe-ddpg", "fqe-mlddpg", "study-train", "study-bench")}
    assert _stale(repo) == trains and len(trains) == 20
    (repo / "params.yaml").write_text(before)

    # a model parameter: only the pre-training stages are out of date (their dependants follow
    # when they rerun), never the collection
    _set(repo, "pretrain", "steps", 30)
    assert _stale(repo) == {f"pretrain@{arm}", f"octopus-pretrain@{octo}",
                                         "bench-pretrain@bench0-unrelated", "bench-pretrain@bench0-redundant",
                                         "repr-pretrain@unrelated-reward"} | {
        f"{stage}@run0-unrelated-{algo}" for stage in ("online", "online-replay")
        for algo in ("ddpg", "mlddpg")}  # ML-DDPG's model pre-trains inside the stage (one
    # params list for both algorithms of the matrix)
    # the learners study: TD3+BC on the reward layer against TD3+BC end to end on the same two
    # seeds (the study's folder holds no run of the paper's ML-DDPG here: no pair with it)
    pairs = json.loads((repo / "data/study/report/metrics.json").read_text())["study"]
    cell = pairs["arm2"]["unrelated"]["1000"]["mlddpg:reward+td3bc"]
    assert cell["vs_end_to_end"]["n_pairs"] == 2 and cell["vs_paper"] is None
    assert "ddpg:predictive/aux+td3bc" in pairs["Pendulum-v1"]["unrelated"]["600"]
    assert "| arm2 | unrelated | 1K | TD3+BC | reward, frozen |" in (
        repo / "data/study/report/report.md").read_text()
    rep = (repo / "data/representation/report/report.md").read_text()
    assert "| arm2 | unrelated | 1000 | ML-DDPG (reward) |" in rep and "discriminates" in rep


@pytest.mark.slow
@pytest.mark.xdist_group("tiny-pipeline")  # one worker builds the shared tiny pipeline once
@pytest.mark.skipif(shutil.which("dvc", path=str(BIN)) is None, reason="dvc is in the dev extra")
def test_the_lock_check_names_each_hash_that_differs(tiny_repro):
    """tools/check_lock.py's comparison on the tiny pipeline's own lock: nothing against
    itself; a changed output hash, a dependency only one side has and changed params each named."""
    import copy
    import importlib.util

    spec = importlib.util.spec_from_file_location(
        "check_lock", Path(__file__).parents[1] / "tools" / "check_lock.py")
    check = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(check)
    lock = yaml.safe_load((tiny_repro.path / "dvc.lock").read_text())
    assert check.compare(lock, lock) == []
    other = copy.deepcopy(lock)
    stage = next(s for s, body in other["stages"].items() if body.get("outs"))
    out = other["stages"][stage]["outs"][0]
    out["md5"] = "0" * 32
    other["stages"][stage]["deps"].append({"path": "data/leftover", "md5": "1" * 32})
    other["stages"][stage]["params"] = {"params.yaml": {"train.steps": -1}}
    assert check.compare(lock, other) == [
        f"{stage}: dep data/leftover: not in the committed lock",
        f"{stage}: out {out['path']}: hash differs", f"{stage}: params differ"]
