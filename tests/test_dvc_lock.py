"""The committed dvc.lock is current: every stage's recorded code and params hashes match the
tree's (``mlddpg.pipeline.lock_check``), and altering a code file makes the check fail."""

import subprocess
from pathlib import Path

import pytest

from mlddpg.pipeline import lock_check

ROOT = Path(__file__).resolve().parents[1]


def test_stale_reads_code_and_params_and_allows_missing_data():
    status = {
        "train@a": [{"changed deps": {"data/erd/arm2-s0.npz": "deleted",       # an output: allowed
                                      "mlddpg/learn": "modified",
                                      "params.yaml": {"train.tau": "modified"}}},
                    {"changed outs": {"data/runs/a": "deleted"}}],
        "collect@arm2": [{"changed outs": {"data/erd/arm2-s0.npz": "deleted"}}],  # outputs only
        "report": ["always changed"],
    }
    tracked = {"mlddpg/learn/ddpg.py", "mlddpg/learn/nets.py", "params.yaml"}
    assert lock_check.stale(status, tracked) == {"train@a": ["mlddpg/learn", "params.yaml:train.tau"]}
    line = lock_check.message({"train@a": ["mlddpg/learn", "params.yaml:train.tau", "x"]})
    assert line.startswith("dvc.lock is stale for 1 stage(s): train@a (mlddpg/learn, "
                           "params.yaml:train.tau, ...); `dvc repro` re-records them")


@pytest.mark.slow
def test_the_committed_lock_is_current():
    found = lock_check.stale(lock_check.dvc_status(ROOT), lock_check.tracked_paths(ROOT))
    assert not found, lock_check.message(found)


@pytest.mark.slow
def test_altering_a_code_file_makes_the_check_fail(tmp_path):
    clone = tmp_path / "clone"
    subprocess.run(["git", "clone", "-q", "--local", str(ROOT), str(clone)], check=True)
    (clone / "mlddpg" / "common" / "atomic.py").open("a").write("# changed\n")
    found = lock_check.stale(lock_check.dvc_status(clone), lock_check.tracked_paths(clone))
    assert "mlddpg/common/atomic.py" in found["collect@arm2"]
    assert lock_check.main(["--repo", str(clone)]) == 1
