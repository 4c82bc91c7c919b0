"""`mlddpg sweep`: dvc.yaml's stages as Ray tasks give what `dvc repro` gives, survive a killed
worker, skip what is up to date and leave dvc.lock so that `dvc repro` reruns nothing."""

import json
import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest
from tinyrepo import BIN, env_of, tiny_repo

from mlddpg.common.errors import UserError
from mlddpg.config.params import Params
from mlddpg.pipeline import sweep as sw

P = Params()


def _stage(cmd: str) -> sw.Stage:
    return sw.Stage("s", sw.calls_of(cmd), [], [])


def test_chained_commands_split_into_calls():
    calls = sw.calls_of("mlddpg pretrain --steps 5 --out 'a b.pt' && mlddpg train --algo ddpg")
    assert calls == [["mlddpg", "pretrain", "--steps", "5", "--out", "a b.pt"],
                     ["mlddpg", "train", "--algo", "ddpg"]]
    assert sw.calls_of(["mlddpg collect", "mlddpg report"]) == [["mlddpg", "collect"],
                                                                 ["mlddpg", "report"]]
    with pytest.raises(UserError, match="`mlddpg` calls"):
        sw.calls_of("python other.py && mlddpg report")
    for shell in ("mlddpg report > log", "mlddpg report | tee x", "mlddpg train --out $OUT"):
        with pytest.raises(UserError, match="plain `mlddpg` calls"):
            sw.calls_of(shell)


def test_folder_outputs_are_swapped_in_whole(tmp_path):
    stage = sw.Stage("s", [], [], ["data/figs", "data/one.json"])
    (tmp_path / "data/figs").mkdir(parents=True)
    (tmp_path / "data/figs/stale.png").write_bytes(b"old")
    sw.write_outputs(tmp_path, stage, {"data/figs/a.png": b"A", "data/figs/sub/b.png": b"B",
                                       "data/one.json": b"{}"})
    assert sorted(str(p.relative_to(tmp_path)) for p in (tmp_path / "data").rglob("*")
                  if p.is_file()) == ["data/figs/a.png", "data/figs/sub/b.png", "data/one.json"]
    assert not list((tmp_path / "data").glob("*.sweep-*"))


def test_a_task_asks_for_the_threads_its_stage_uses():
    """The one thread rule (common.threads.thread_count) plus the evaluation worker: the rule's one
    thread for any seed count, train.threads = 2 two; with train.eval_workers = 1 the worker's too."""
    train = "mlddpg train --seeds 0-4 --steps 40000"
    assert sw.cpus(_stage(train), P) == 1
    assert sw.cpus(_stage(train), Params(train=P.train.__class__(threads=2))) == 2
    assert sw.cpus(_stage("mlddpg train --seeds 3 --steps 40000"), P) == 1
    worker = Params(train=P.train.__class__(eval_workers=1))
    assert sw.cpus(_stage(train), worker) == 2
    assert sw.cpus(_stage("mlddpg train --seeds 0 --steps 100"), worker) == 2
    assert sw.cpus(_stage("mlddpg collect --env arm2 && mlddpg pretrain --seeds 0-4"), P) == 1
    # a call's --threads wins over its setting; fqe counts as every command does
    assert sw.cpus(_stage(train + " --threads 2"), P) == 2
    assert sw.cpus(_stage("mlddpg fqe data/runs --threads 2"), P) == 2
    assert sw.cpus(_stage("mlddpg fqe data/runs"), Params(fqe=P.fqe.__class__(threads=2))) == 2


def test_a_retried_training_call_resumes_its_checkpoint(tmp_path):
    call = ["mlddpg", "train", "--algo", "ddpg", "--out", "data/runs/x"]
    assert sw._resumable(call, tmp_path) == call
    (tmp_path / "data/runs/x").mkdir(parents=True)
    (tmp_path / "data/runs/x/checkpoint.pt").write_bytes(b"")
    assert sw._resumable(call, tmp_path) == [*call, "--resume"]
    assert sw._resumable(["mlddpg", "eval", "--out", "data/runs/x"], tmp_path)[-1] != "--resume"


def _sweep(repo: Path, work: Path, *args: str) -> subprocess.Popen:
    return subprocess.Popen([str(BIN / "mlddpg"), "sweep", *args], cwd=repo,
                            env=env_of(repo) | {"MLDDPG_SWEEP_WORK": str(work)},
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def _kill_worker_after_a_checkpoint(proc: subprocess.Popen, work: Path, run: str,
                                    timeout: float = 600) -> bool:
    """SIGKILL the Ray worker whose stage subprocess trains ``run`` once a checkpoint of it
    exists in its work folder and the run is unfinished. True if it was killed."""
    end = time.time() + timeout
    while time.time() < end and proc.poll() is None:
        folders = [c.parent for c in work.glob(f"*/{run}/checkpoint.pt")]
        if folders and not (folders[0] / "policy.pt").exists():
            found = subprocess.run(["pgrep", "-f", f"mlddpg train .*--out {run}"],
                                   capture_output=True, text=True).stdout.split()
            for pid in found:
                try:
                    parent = int(Path(f"/proc/{pid}/stat").read_text().split()[3])
                except (OSError, ValueError, IndexError):
                    continue  # it has just finished
                os.kill(parent, signal.SIGKILL)
                return True
        time.sleep(0.02)
    return False


def _curves(repo: Path) -> dict[str, bytes]:
    return {str(p.relative_to(repo)): p.read_bytes() for p in sorted(repo.glob("data/**/curve.csv"))}


EVALS = "eval@*"  # the arm's evaluations and what they need: collect, pretrain, 2 trainings, 2 evals


@pytest.mark.slow
@pytest.mark.xdist_group("tiny-pipeline")  # one worker builds the shared tiny pipeline once
@pytest.mark.skipif(shutil.which("dvc", path=str(BIN)) is None, reason="dvc is in the dev extra")
def test_sweep_equals_dvc_repro_survives_a_killed_worker_and_skips_when_done(tiny_repro, tmp_path):
    """On the arm's evaluations and the stages they need (the rest of the tiny pipeline takes
    the same path through the sweep): what `dvc repro` gave, bit for bit."""
    pytest.importorskip("ray")
    repo, work = tiny_repo(tmp_path / "repo"), tmp_path / "work"
    proc = _sweep(repo, work, "--only", EVALS)
    run = "data/runs/arm2-unrelated-1000-ddpg"
    killed = _kill_worker_after_a_checkpoint(proc, work, run)
    out, _ = proc.communicate(timeout=900)
    assert proc.returncode == 0, out[-3000:]
    assert killed, "the training stage finished before a checkpoint could be caught"
    # the retry continued the run from the checkpoint its work folder kept
    assert "stage ddpg@arm2-unrelated-1000: resumed from its checkpoint" in out, out[-2000:]
    assert not any(work.iterdir())  # finished stages leave no work folder
    assert "6 ran, 0 skipped, 0 failed" in out, out[-2000:]
    # byte-identical curves (the killed stage resumed from its checkpoint) and evaluations
    mine, theirs = _curves(repo), _curves(tiny_repro.path)
    assert len(mine) == 2, sorted(mine)
    assert all(mine[k] == theirs[k] for k in mine), [k for k in mine if mine[k] != theirs[k]]
    evals = [p.relative_to(repo) for p in sorted(repo.glob("data/eval/*/eval.json"))]
    assert len(evals) == 2 and all((repo / e).read_text() == (tiny_repro.path / e).read_text() for e in evals)
    assert "Ray" not in out and "INFO" not in out  # Ray's own logs stay in its log folder
    # a second sweep skips every stage; `dvc status` after the sweep finds none of them stale
    proc = _sweep(repo, work, "--only", EVALS)
    out, _ = proc.communicate(timeout=600)
    assert proc.returncode == 0 and "0 ran, 6 skipped" in out, out[-2000:]
    status = subprocess.run([str(BIN / "dvc"), "status", "--json"], cwd=repo, env=env_of(repo),
                            capture_output=True, text=True, check=True)
    stale = set(json.loads(status.stdout))
    assert "report" in stale and not {s for s in stale if s.startswith(("eval@", "collect@", "pretrain@"))
                                      or s.split("@")[0] in ("ddpg", "mlddpg")}
    proc = _sweep(repo, work, "--only", "nothing@*")
    out, _ = proc.communicate(timeout=600)
    assert proc.returncode == 2 and "matches no stage" in out and len(out.strip().splitlines()) == 1


def test_sweep_bad_input_one_line_exit_2(tmp_path):
    r = subprocess.run([str(BIN / "mlddpg"), "sweep"], cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 2 and "no dvc.yaml here" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


def test_the_view_counts_stages_and_lists_the_running_and_failed():
    pytest.importorskip("ray")
    from rich.console import Console

    from mlddpg.cli.sweep import view
    from mlddpg.pipeline.ray_tasks import SweepResult

    result = SweepResult({"collect@arm2": "done", "pretrain@a": "done", "ddpg@a": "running",
                          "mlddpg@a": "failed", "eval@a-mlddpg": "blocked", "report": "waiting",
                          "bench-collect@0": "skipped"}, seconds={"mlddpg@a": 12.0})
    console = Console(width=120, record=True, force_terminal=False)
    console.print(view(result, {"ddpg@a": time.time() - 3}))
    text = console.export_text()
    assert "done 2" in text and "running 1" in text and "failed 1" in text and "skipped 1" in text
    lines = {ln.split()[1]: ln.split()[0] for ln in text.splitlines()[1:] if ln.strip()}
    assert lines == {"ddpg@a": "running", "mlddpg@a": "failed", "eval@a-mlddpg": "blocked"}
    assert "collect@arm2" not in text  # finished stages are counted, not listed
