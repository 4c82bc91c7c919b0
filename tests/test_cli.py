import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from mlddpg.cli import app
from mlddpg.common.errors import UserError
from mlddpg.config.params import Params, load_params
from mlddpg.data import collect, erd

runner = CliRunner()


def test_collect_writes_valid_erd(tmp_path, params_file):
    out = tmp_path / "sub" / "arm.npz"
    r = runner.invoke(app, ["collect", "--size", "1200", "--seed", "3", "--out", str(out),
                            "--params", str(params_file)])
    assert r.exit_code == 0, r.output
    data = erd.load(out)
    assert data.size == 1200 and data.meta["seed"] == 3 and data.meta["episodes"] == 2
    again = collect.collect(Params(), "arm2", 1200, 3)
    np.testing.assert_array_equal(data.arrays["obs_unrelated"], again.arrays["obs_unrelated"])


def test_defaults_come_from_params_file(tmp_path):
    params = tmp_path / "p.yaml"
    out = tmp_path / "from-params.npz"
    params.write_text(f"collect: {{size: 250, seed: 4, out: {out}}}\narm2: {{velocity_weight: 0.2}}\n")
    r = runner.invoke(app, ["collect", "--params", str(params)])
    assert r.exit_code == 0, r.output
    data = erd.load(out)
    assert data.size == 250 and data.meta["seed"] == 4
    assert data.meta["env_params"]["velocity_weight"] == 0.2


def _keeps(path: Path, args):
    before = path.read_bytes()
    r = runner.invoke(app, args)
    assert r.exit_code == 2, r.output
    assert path.read_bytes() == before
    assert len(r.stderr.strip().splitlines()) == 1, r.stderr
    return r.stderr


def test_bad_input_exit_2_and_nothing_overwritten(tmp_path, params_file):
    existing = tmp_path / "keep.npz"
    existing.write_bytes(b"precious")
    base = ["collect", "--size", "100", "--out", str(existing)]
    defaults = ["--params", str(params_file)]
    assert "unknown env 'mars'" in _keeps(existing, base + defaults + ["--env", "mars"])
    assert "--size must be > 0" in _keeps(existing, ["collect", "--size", "-5", "--out",
                                                     str(existing), *defaults])
    bad_params = tmp_path / "bad.yaml"
    bad_params.write_text("collect: {sise: 3}\n")
    assert "unknown key params.collect.sise" in _keeps(existing, base + ["--params",
                                                                         str(bad_params)])
    blocker = tmp_path / "file"
    blocker.write_text("x")
    r = runner.invoke(app, ["collect", "--size", "100", "--out", str(blocker / "x" / "a.npz"),
                            *defaults])
    assert r.exit_code == 2 and "cannot create folder" in r.stderr


def test_console_script_runs(tmp_path, params_file):
    exe = Path(sys.executable).parent / "mlddpg"
    r = subprocess.run([str(exe), "collect", "--env", "nope", "--params", str(params_file)],
                       capture_output=True, text=True, cwd=tmp_path,
                       env=os.environ | {"TERMINAL_WIDTH": "200"})
    assert r.returncode == 2 and "unknown env" in r.stderr
    r = subprocess.run([str(exe), "--help"], capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0 and "collect" in r.stdout


def test_pretrain_and_train_cli(arm_erd_file, tmp_path, params_file):
    model = tmp_path / "models" / "m.pt"
    r = runner.invoke(app, ["pretrain", "--data", str(arm_erd_file), "--obs", "redundant",
                            "--size", "2000", "--seeds", "0-1", "--steps", "30", "--out", str(model),
                            "--params", str(params_file)])
    assert r.exit_code == 0, r.output
    assert model.exists() and (tmp_path / "models" / "m.loss.csv").exists()
    run = tmp_path / "run"
    args = ["train", "--algo", "mlddpg", "--obs", "redundant", "--data", str(arm_erd_file),
            "--size", "2000", "--model", str(model), "--seeds", "1", "--steps", "20",
            "--eval-interval", "10", "--checkpoint-interval", "10", "--out", str(run),
            "--params", str(params_file)]
    r = runner.invoke(app, args)
    assert r.exit_code == 0, r.output
    lines = (run / "curve.csv").read_text().splitlines()
    assert lines[0] == ("step,seed,return,saturation_share,final_distance,mean_q,"
                        "discounted_return,limit_share,terminated_share")
    assert [ln.split(",")[:2] for ln in lines[1:]] == [["10", "1"], ["20", "1"]]
    assert json_load(run / "run.json")["status"] == "complete"
    # bad inputs: one line, exit 2
    for bad, msg in [(["--obs", "pixels"], "unknown --obs 'pixels'"),
                     (["--seeds", "x"], "bad --seeds"),
                     (["--seeds", "5"], "no pre-trained model for seed 5"),
                     (["--size", "999999"], "out of range"),
                     (["--obs", "unrelated"], "pre-trained on o_redundant, not o_unrelated"),
                     (["--size", "1500"], "pre-trained on 2000 transitions"),
                     (["--algo", "ppo"], "--algo must be one of"),
                     (["--model", str(tmp_path / "none.pt")], "model file not found"),
                     (["--objective", "sale", "--model", str(tmp_path / "none-sale.pt")],
                      "--objective sale --out"),   # the hint makes the model asked for
                     (["--data", str(model)], "not an mlddpg ERD"),
                     (["--model", str(arm_erd_file)], "unreadable model file")]:
        r = runner.invoke(app, args + bad)
        assert r.exit_code == 2, (bad, r.output)
        assert msg in r.stderr and len(r.stderr.strip().splitlines()) == 1, (bad, r.stderr)
    # a model of the arm on another plant's data: the line names the plants, not the types
    from mlddpg.learn import layer1

    other = erd.load(arm_erd_file).prefix(2000)
    other.meta["env"] = "HalfCheetah-v5"
    req = layer1.Layer1Request(other, "redundant", (1,), load_params(params_file).network, model)
    with pytest.raises(UserError, match=r"another plant's data \(arm2, 24 inputs\), not HalfCheetah-v5's"):
        layer1.weights("pretrained", req)


def test_train_takes_the_objective_from_the_model(arm_erd_file, tmp_path, params_file):
    """`train --model M` learns on the objective M records; an agreeing --objective is
    accepted, a disagreeing one is one line, exit 2."""
    model = tmp_path / "m-reward.pt"
    r = runner.invoke(app, ["pretrain", "--data", str(arm_erd_file), "--obs", "unrelated",
                            "--size", "2000", "--seeds", "0", "--steps", "10", "--objective",
                            "reward", "--out", str(model), "--params", str(params_file)])
    assert r.exit_code == 0, r.output
    args = ["train", "--algo", "mlddpg", "--obs", "unrelated", "--data", str(arm_erd_file),
            "--size", "2000", "--model", str(model), "--seeds", "0", "--steps", "10",
            "--eval-interval", "10", "--params", str(params_file)]
    r = runner.invoke(app, args + ["--out", str(tmp_path / "a")])
    assert r.exit_code == 0, r.output
    assert json_load(tmp_path / "a" / "run.json")["objective"] == "reward"
    r = runner.invoke(app, args + ["--objective", "reward", "--out", str(tmp_path / "b")])
    assert r.exit_code == 0, r.output
    r = runner.invoke(app, args + ["--objective", "predictive", "--out", str(tmp_path / "c")])
    assert r.exit_code == 2 and "pre-trained with objective reward" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and not (tmp_path / "c").exists()


def test_threads_flag_and_omp_num_threads(arm_erd_file, tmp_path, params_file, monkeypatch):
    """The engine's rule takes 1 thread (4 seeds too) whatever OMP_NUM_THREADS says (it is not
    read), --threads replaces it; pretrain and eval take --threads; run.json records the count."""
    args = ["train", "--algo", "ddpg", "--obs", "unrelated", "--data", str(arm_erd_file), "--size",
            "2000", "--seeds", "0-3", "--steps", "10", "--eval-interval", "10", "--params",
            str(params_file)]
    monkeypatch.delenv("OMP_NUM_THREADS", raising=False)
    used = {}
    for name, extra, env in [("rule", [], None), ("shell", [], "2"), ("flag", ["--threads", "2"], "1")]:
        if env is not None:
            monkeypatch.setenv("OMP_NUM_THREADS", env)
        r = runner.invoke(app, args + extra + ["--out", str(tmp_path / name)])
        assert r.exit_code == 0, r.output
        used[name] = json_load(tmp_path / name / "run.json")["engine"]["threads"]
    assert used == {"rule": 1, "shell": 1, "flag": 2}
    # the thread count is how, not what: a checkpoint's run is the same under another count
    from mlddpg.learn.checkpoint import same_run
    ident = json_load(tmp_path / "rule" / "run.json")
    ident = {"run": {"seeds": [0, 1]}, "train": {"steps": 10, "threads": 0}, "plant": ident["plant"]}
    assert same_run(ident, ident | {"train": {"steps": 10, "threads": 1}})
    assert not same_run(ident, ident | {"train": {"steps": 20, "threads": 0}})
    # --force starts over: an earlier `mlddpg eval` of the folder goes with the old run
    (tmp_path / "rule" / "eval.json").write_text("{}")
    r = runner.invoke(app, args + ["--force", "--out", str(tmp_path / "rule")])
    assert r.exit_code == 0 and not (tmp_path / "rule" / "eval.json").exists()
    monkeypatch.setenv("OMP_NUM_THREADS", "many")  # not read: no error
    r = runner.invoke(app, args + ["--out", str(tmp_path / "bad")])
    assert r.exit_code == 0, r.output
    r = runner.invoke(app, ["eval", str(tmp_path / "rule"), "--threads", "0", "--no-record",
                            "--params", str(params_file)])
    assert r.exit_code == 2 and "--threads must be > 0, got 0" in r.stderr
    r = runner.invoke(app, ["pretrain", "--data", str(arm_erd_file), "--size", "2000", "--seeds", "0",
                            "--steps", "5", "--threads", "1", "--out", str(tmp_path / "m.pt"),
                            "--params", str(params_file)])
    assert r.exit_code == 0, r.output


def json_load(path):
    import json

    return json.loads(Path(path).read_text())


@pytest.mark.slow
def test_sigkill_then_resume_matches_uninterrupted(arm_erd_file, tmp_path, params_file):
    import signal
    import time

    import torch

    exe = str(Path(sys.executable).parent / "mlddpg")
    base = [exe, "train", "--algo", "ddpg", "--obs", "unrelated", "--data", str(arm_erd_file),
            "--size", "3000", "--seeds", "0-1", "--steps", "400", "--eval-interval", "100",
            "--checkpoint-interval", "50", "--params", str(params_file)]
    full, cut = tmp_path / "full", tmp_path / "cut"
    subprocess.run(base + ["--out", str(full)], check=True, capture_output=True)
    proc = subprocess.Popen(base + ["--out", str(cut)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    deadline = time.time() + 60
    while not (cut / "checkpoint.pt").exists() and time.time() < deadline:
        time.sleep(0.01)
    checkpointed = (cut / "checkpoint.pt").exists()  # before the kill: what --resume starts from
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert checkpointed, "no checkpoint within 60 s: --resume would start from scratch"
    assert proc.returncode == -signal.SIGKILL, "the run ended before the kill"
    assert not (cut / "policy.pt").exists(), "killed too late to test anything"
    subprocess.run(base + ["--out", str(cut), "--resume"], check=True, capture_output=True)
    a = torch.load(full / "policy.pt", weights_only=True)
    b = torch.load(cut / "policy.pt", weights_only=True)
    for part in ("actor", "critic"):
        assert all(torch.equal(a[part][k], b[part][k]) for k in a[part]), part
    assert (full / "curve.csv").read_text() == (cut / "curve.csv").read_text()


def test_help_at_80_columns_shows_whole_default_paths():
    env = dict(os.environ, COLUMNS="80", TERM="xterm")
    out = subprocess.run([sys.executable, "-m", "mlddpg", "train", "--help"], capture_output=True,
                         text=True, env=env, cwd=Path(__file__).parents[1], check=True).stdout
    assert "…" not in out
    flat = "".join(line.strip("│ ").strip() for line in out.splitlines())
    assert "data/models/{env}-{obs}-{size}{objective}.pt" in flat.replace(" ", "")
    assert "--no-resume" not in out and "--resume" in out


def test_without_a_terminal_progress_is_plain_lines():
    from mlddpg.cli.progress import LogLines, seeds_label

    t = [0.0]
    lines: list[str] = []
    log = LogLines("train x", 1000, "steps", every=10.0, write=lines.append, clock=lambda: t[0])
    for _ in range(4):      # 100 steps per 4 s: a line at 12 s (after 10 s), none before
        t[0] += 4.0
        log.advance(100)
    assert lines == ["train x: 300/1,000 steps, 25 steps/s, 0:12 elapsed, 0:28 left"]
    log.extra = ", eval return -12.5"
    log.finish()
    assert lines[-1] == "train x: 400/1,000 steps, 25 steps/s, 0:16 elapsed, 0:24 left, eval return -12.5"
    assert seeds_label([0, 1, 2, 3, 5, 7, 8]) == "0-3,5,7-8"
