"""Faults a long run meets, each through the CLI: two writers on one run folder, SIGINT and
SIGTERM, a full disk, a torn or corrupted checkpoint, non-finite data, a resume after the code
changed. Each case checks the exit code, the one line, and that nothing earlier was lost
(the files' checksums before and after)."""

import hashlib
import os
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import torch
from killing import ctrl_c_default
from typer.testing import CliRunner

from mlddpg.cli import app
from mlddpg.common.atomic import checksum
from mlddpg.common.errors import DataError
from mlddpg.data import erd
from mlddpg.learn import checkpoint as checkpoints

runner = CliRunner()
SMALL = ["--size", "3000", "--seeds", "0-1"]
LONG, EVERY = 1200, 200  # a run long enough to interrupt after its first checkpoints
HELD = """
import sys, time
from mlddpg.common.folder_lock import hold
with hold(sys.argv[1], "test"):
    print("held", flush=True)
    time.sleep(120)
"""


@pytest.fixture(scope="module")
def params(tmp_path_factory) -> str:
    p = tmp_path_factory.mktemp("faults") / "params.yaml"
    p.write_text("network: {hidden: 16}\n")
    return str(p)


@pytest.fixture(scope="module")
def uninterrupted(arm_erd_file, params, tmp_path_factory) -> Path:
    """The uninterrupted run the interrupted ones must end identical to."""
    out = tmp_path_factory.mktemp("faults") / "full"
    r = runner.invoke(app, _train(arm_erd_file, params, out, steps=LONG, every=EVERY))
    assert r.exit_code == 0, r.output
    return out


def _train(erd_file, params, out, *extra, steps=40, every=20) -> list[str]:
    return ["train", "--algo", "ddpg", "--data", str(erd_file), *SMALL, "--steps", str(steps),
            "--eval-interval", str(every), "--checkpoint-interval", str(every), "--params", params,
            "--out", str(out), *extra]


def _one_line(r, code: int, match: str) -> str:
    assert r.exit_code == code, r.output
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.output, r.stderr
    assert match in lines[0], lines[0]
    return lines[0]


def _sums(folder: Path) -> dict[str, str]:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir())
            if p.is_file() and p.name != ".lock"}


def _cli(args, preexec_fn=None, **kw) -> subprocess.Popen:
    def preexec() -> None:   # Ctrl-C at its default, then the test's own limits
        ctrl_c_default()
        if preexec_fn is not None:
            preexec_fn()

    return subprocess.Popen([sys.executable, "-m", "mlddpg", *args], stderr=subprocess.PIPE,
                            text=True, env=os.environ | {"COLUMNS": "200"}, preexec_fn=preexec, **kw)


def test_a_second_writer_is_refused_with_the_holders_pid(arm_erd_file, params, tmp_path):
    out = tmp_path / "run"
    assert runner.invoke(app, _train(arm_erd_file, params, out)).exit_code == 0
    before = _sums(out)
    holder = subprocess.Popen([sys.executable, "-c", HELD, str(out)], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        line = _one_line(runner.invoke(app, _train(arm_erd_file, params, out, "--force")), 2,
                         f"pid {holder.pid}")
        assert "in use" in line and _sums(out) == before  # --force removed nothing
        _one_line(runner.invoke(app, ["eval", str(out), "--params", params]), 2, f"pid {holder.pid}")
        assert _sums(out) == before
    finally:
        holder.kill()
        holder.wait()
    r = runner.invoke(app, _train(arm_erd_file, params, out, "--force"))  # a dead holder: no block
    assert r.exit_code == 0, r.output


def _interrupt(args, folder: Path, sig=signal.SIGINT, wait_for: str = "checkpoint.pt") -> tuple[int, str]:
    """Run ``args``, send ``sig`` once ``folder/wait_for`` is on disk; (exit code, stderr)."""
    proc = _cli(args)
    t0 = time.time()
    while not (folder / wait_for).exists() and proc.poll() is None and time.time() - t0 < 120:
        time.sleep(0.02)
    proc.send_signal(sig)
    _, stderr = proc.communicate(timeout=120)
    return proc.returncode, stderr


@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_an_interrupt_checkpoints_the_current_step_and_resumes_exactly(arm_erd_file, params, tmp_path,
                                                                        uninterrupted, sig, code):
    args = _train(arm_erd_file, params, tmp_path / "cut", steps=LONG, every=EVERY)
    got, stderr = _interrupt(args, tmp_path / "cut", sig)
    assert got == code, stderr
    line = stderr.strip().splitlines()[-1]
    assert "checkpoint at step" in line and "--resume continues" in line, stderr
    step = int(line.split("checkpoint at step ")[1].split(":")[0])
    ck = torch.load(tmp_path / "cut" / "checkpoint.pt", weights_only=True)
    assert ck["step"] == step and EVERY <= step < LONG
    assert not (tmp_path / "cut" / "policy.pt").exists()
    r = runner.invoke(app, args + ["--resume"])
    assert r.exit_code == 0, r.output
    for name in ("curve.csv", "policy.pt"):
        assert (tmp_path / "cut" / name).read_bytes() == (uninterrupted / name).read_bytes()


def test_ctrl_c_before_the_first_periodic_checkpoint_says_what_it_kept(arm_erd_file, params, tmp_path):
    """No checkpoint is due (the interval is longer than the run): Ctrl-C still keeps one at
    the current step and its line names that step, or, before the first step, says so."""
    out = tmp_path / "cut"
    args = _train(arm_erd_file, params, out, steps=200_000, every=200_000)
    proc = _cli(args)
    time.sleep(8)
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=120)
    line = stderr.strip().splitlines()[-1]
    assert proc.returncode == 130 and "Traceback" not in stderr, stderr
    if (out / "checkpoint.pt").exists():
        step = torch.load(out / "checkpoint.pt", weights_only=True)["step"]
        assert f"checkpoint at step {step}: --resume continues" in line and 0 < step < 200_000, stderr
    else:
        assert "checkpoint" not in line and "no file was left half-written" in line, stderr


def test_the_same_run_twice_gives_the_same_bits_its_timings_apart(arm_erd_file, params, uninterrupted,
                                                                  tmp_path):
    """What a stage hashes (run.json, checkpoint.pt, policy.pt, curve.csv) is bit-identical for
    the same seed in another folder; the session's wall time and evaluation counts live in
    timing.json, which .dvcignore keeps out of DVC's hashes."""
    again = tmp_path / "elsewhere" / "again"
    r = runner.invoke(app, _train(arm_erd_file, params, again, steps=LONG, every=EVERY))
    assert r.exit_code == 0, r.output
    for name in ("run.json", "checkpoint.pt", "policy.pt", "curve.csv"):
        assert (again / name).read_bytes() == (uninterrupted / name).read_bytes(), name
    assert "wall_seconds" not in (again / "run.json").read_text()
    timing = __import__("json").loads((again / "timing.json").read_text())
    assert timing["wall_seconds_last_session"] > 0
    ignored = (Path(__file__).parents[1] / ".dvcignore").read_text().splitlines()
    assert "timing.json" in ignored


def _limit_file_size(limit: int):
    def preexec():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)   # write() then fails with EFBIG
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return preexec


def test_a_full_disk_during_a_checkpoint_keeps_the_previous_one(arm_erd_file, params, tmp_path,
                                                                uninterrupted):
    out = tmp_path / "run"
    args = _train(arm_erd_file, params, out, steps=LONG, every=EVERY)
    assert _interrupt(args, out)[0] == 130
    before = _sums(out)
    size = (out / "checkpoint.pt").stat().st_size
    proc = _cli(args + ["--resume"], preexec_fn=_limit_file_size(size // 2))
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 1, stderr
    line = stderr.strip().splitlines()[-1]
    assert "WriteFailed" in line and "checkpoint.pt" in line, stderr
    assert _sums(out) == before and not list(out.glob(".*.tmp"))
    r = runner.invoke(app, args + ["--resume"])
    assert r.exit_code == 0, r.output
    assert (out / "curve.csv").read_bytes() == (uninterrupted / "curve.csv").read_bytes()


def test_a_full_disk_during_collection_leaves_nothing(params, tmp_path):
    out = tmp_path / "erd.npz"
    proc = _cli(["collect", "--size", "2000", "--out", str(out), "--params", params],
                preexec_fn=_limit_file_size(100_000))
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 1 and "cannot write" in stderr.strip().splitlines()[-1], stderr
    assert not out.exists() and not list(tmp_path.glob(".*.tmp"))


@pytest.mark.parametrize("damage", ["truncate", "flip"])
def test_a_damaged_newest_checkpoint_falls_back_to_the_previous(arm_erd_file, params, tmp_path,
                                                                uninterrupted, damage):
    out = tmp_path / "run"
    args = _train(arm_erd_file, params, out, steps=LONG, every=EVERY)
    assert _interrupt(args, out, wait_for=checkpoints.PREVIOUS)[0] == 130
    newest, previous = out / checkpoints.NEWEST, out / checkpoints.PREVIOUS
    step = torch.load(previous, weights_only=True)["step"]
    assert step >= EVERY and torch.load(newest, weights_only=True)["step"] > step
    blob = bytearray(newest.read_bytes())
    if damage == "truncate":
        blob = blob[: len(blob) // 2]
    else:  # bytes inside the largest stored tensor: the zip container still reads
        ck = torch.load(newest, weights_only=True)
        w = ck["learner"]["critic"]["state.linear.weight"].numpy().tobytes()
        at = bytes(blob).index(w[:64]) + 8
        blob[at:at + 4] = bytes(b ^ 0xFF for b in blob[at:at + 4])
    newest.write_bytes(bytes(blob))
    r = runner.invoke(app, args + ["--resume"])
    assert r.exit_code == 0, r.output
    assert "previous checkpoint" in r.stderr and f"step {step}" in r.stderr, r.stderr
    for name in ("curve.csv", "policy.pt"):
        assert (out / name).read_bytes() == (uninterrupted / name).read_bytes()
    assert not previous.exists()  # a complete run keeps its final checkpoint only
    newest.write_bytes(b"torn")
    previous.write_bytes(b"torn too")
    _one_line(runner.invoke(app, args + ["--resume"]), 2, "both checkpoints are damaged")
    r = runner.invoke(app, _train(arm_erd_file, params, out, "--force", steps=EVERY // 2))
    assert r.exit_code == 0 and not previous.exists()  # --force removed both and started over
    assert torch.load(newest, weights_only=True)["step"] == EVERY // 2


def test_non_finite_data_names_the_field_and_row(arm_erd, params, tmp_path):
    arrays = {k: v.copy() for k, v in arm_erd.arrays.items()}
    arrays["reward"][17] = np.nan
    with pytest.raises(DataError, match="reward row 17 is nan"):
        erd.save(erd.ERD(arrays, arm_erd.meta), tmp_path / "x.npz")
    assert not (tmp_path / "x.npz").exists()
    path = tmp_path / "bad.npz"  # written by other means: the loader says the same
    np.savez(path, meta=np.array(__import__("json").dumps(arm_erd.meta)), **arrays)
    r = runner.invoke(app, ["train", "--data", str(path), *SMALL, "--params", params, "--out",
                            str(tmp_path / "r")])
    _one_line(r, 2, "reward row 17 is nan")


def test_a_resume_after_a_code_change_is_refused_unless_allowed(arm_erd_file, params, tmp_path):
    out = tmp_path / "run"
    args = _train(arm_erd_file, params, out, steps=40)
    assert runner.invoke(app, args).exit_code == 0
    path = out / checkpoints.NEWEST
    ck = torch.load(path, weights_only=True)
    mine = ck["code"]["code_sha256"]
    ck.pop("checksum")
    ck["code"] = ck["code"] | {"code_sha256": "0" * 64}
    torch.save(ck | {"checksum": checksum(ck)}, path)  # a checkpoint of other code, intact
    before = _sums(out)
    line = _one_line(runner.invoke(app, args + ["--resume"]), 2, "--allow-code-change")
    assert "000000000000" in line and mine[:12] in line and _sums(out) == before
    r = runner.invoke(app, args + ["--resume", "--allow-code-change"])
    assert r.exit_code == 0, r.output


def test_the_sweep_forwards_sigterm_to_its_stage(tmp_path):
    """A Ray task's body (``sweep.run_in``) passes SIGTERM on to the `mlddpg` call it runs, so
    a training stage checkpoints before the worker goes."""
    import threading

    from mlddpg.pipeline import sweep

    child = ("import signal, sys, time; signal.signal(signal.SIGTERM, lambda *a: sys.exit(143)); "
             "time.sleep(60)")
    timer = threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGTERM))
    timer.start()
    t0 = time.time()
    code, _ = sweep._run_call([sys.executable, "-c", child], tmp_path, dict(os.environ))
    timer.join()
    assert code == 143 and time.time() - t0 < 30
