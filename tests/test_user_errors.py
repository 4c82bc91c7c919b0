"""What a user gets wrong, command by command: one line, exit 2 for bad input, exit 1 for our
failures, exit 130 for Ctrl-C, no traceback, nothing that looks complete left behind."""

import os
import signal
import subprocess
import sys
import time

import pytest
import torch
from killing import ctrl_c_default
from typer.testing import CliRunner

from mlddpg.cli import app

runner = CliRunner()
SMALL = ["--size", "3000", "--seeds", "0-1"]


def _fails(args, code=2, *, match: str):
    r = runner.invoke(app, args)
    assert r.exit_code == code, (args, r.output)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.output, r.stderr
    assert match in lines[0], lines[0]
    return lines[0]


def _params(tmp_path, text: str = "") -> str:
    p = tmp_path / "params.yaml"
    p.write_text(text or "# built-in defaults\n")
    return str(p)


def test_data_from_another_plant_is_refused_unless_asked(arm_erd_file, tmp_path):
    other = _params(tmp_path, "arm2: {damping: [2.0, 0.5]}\n")
    base = ["train", "--algo", "ddpg", "--data", str(arm_erd_file), *SMALL, "--steps", "20",
            "--eval-interval", "10", "--params", other]
    line = _fails(base + ["--out", str(tmp_path / "r")],
                  match="arm2.damping: data [1.0, 0.5], params [2.0, 0.5]")
    assert "--plant-mismatch-ok" in line and not (tmp_path / "r").exists()
    r = runner.invoke(app, base + ["--out", str(tmp_path / "ok"), "--plant-mismatch-ok"])
    assert r.exit_code == 0, r.output
    blob = torch.load(tmp_path / "ok" / "policy.pt", weights_only=True)
    assert blob["plant"]["damping"] == [1.0, 0.5]  # the ERD's plant, not the params file's


def test_a_diverging_pretraining_names_seed_and_step(arm_erd_file, tmp_path):
    params = _params(tmp_path, "pretrain: {lr: 1.0e+6}\n")
    out = tmp_path / "m.pt"
    line = _fails(["pretrain", "--data", str(arm_erd_file), *SMALL, "--steps", "300", "--out",
                   str(out), "--params", params], 1, match="TrainingDiverged")
    assert "for seed" in line and "pre-training step" in line
    assert not out.exists() and not list(tmp_path.glob("*.tmp"))


def test_first_command_in_a_fresh_clone_says_how_to_make_its_input(tmp_path):
    params = _params(tmp_path)
    line = _fails(["train", "--data", str(tmp_path / "erd.npz"), "--params", params],
                  match="ERD file not found")
    assert f"mlddpg collect --env arm2 --out {tmp_path / 'erd.npz'}" in line


def test_missing_model_says_how_to_pretrain(arm_erd_file, tmp_path):
    line = _fails(["train", "--algo", "mlddpg", "--data", str(arm_erd_file), *SMALL,
                   "--model", str(tmp_path / "m.pt"), "--params", _params(tmp_path)],
                  match="model file not found")
    assert "mlddpg pretrain --data" in line and "--obs unrelated --size 3000" in line


def test_a_finished_run_is_not_overwritten_by_accident(arm_erd_file, tmp_path):
    args = ["train", "--algo", "ddpg", "--data", str(arm_erd_file), *SMALL, "--steps", "20",
            "--eval-interval", "10", "--out", str(tmp_path / "run"), "--params", _params(tmp_path)]
    assert runner.invoke(app, args).exit_code == 0
    before = (tmp_path / "run" / "curve.csv").read_bytes()
    line = _fails(args, match="holds a checkpoint")
    assert "--resume" in line and (tmp_path / "run" / "curve.csv").read_bytes() == before
    assert runner.invoke(app, args + ["--force"]).exit_code == 0


def test_report_takes_only_the_evaluations_of_its_runs(arm_erd_file, tmp_path):
    """An evaluations folder holding another runs folder's evaluation (same env, obs, size and
    algo) must not put it into a report of runs that were never evaluated."""
    params = _params(tmp_path, "report: {final_steps: 20}\n")
    common = ["--data", str(arm_erd_file), *SMALL, "--steps", "40", "--eval-interval", "10",
              "--params", params]
    for folder in ("mine", "other"):
        r = runner.invoke(app, ["train", "--algo", "ddpg", *common, "--out", str(tmp_path / folder / "ddpg")])
        assert r.exit_code == 0, r.output
    ev = runner.invoke(app, ["eval", str(tmp_path / "other" / "ddpg"), "--no-record", "--out",
                             str(tmp_path / "evals" / "other"), "--params", params])
    assert ev.exit_code == 0, ev.output
    for runs, expected in (("mine", 0), ("other", 1)):
        r = runner.invoke(app, ["report", "--runs", str(tmp_path / runs), "--out",
                                str(tmp_path / runs / ".rep"), "--evals", str(tmp_path / "evals"),
                                "--no-probe", "--params", params])
        assert r.exit_code == 0, r.output
        md = (tmp_path / runs / ".rep" / "report.md").read_text()
        assert md.count("## Final policies") == expected, (runs, md)


def _interrupt(cmd: list[str], ready, timeout: float = 120) -> tuple[int, str]:
    """Run ``cmd``, send Ctrl-C (SIGINT) once ``ready()`` holds, return (exit code, stderr)."""
    proc = subprocess.Popen([sys.executable, "-m", "mlddpg", *cmd], stderr=subprocess.PIPE, text=True,
                            env=os.environ | {"COLUMNS": "200"}, preexec_fn=ctrl_c_default)
    t0 = time.time()
    while not ready() and time.time() - t0 < timeout and proc.poll() is None:
        time.sleep(0.05)
    assert ready() and proc.poll() is None, "the command ended before it could be interrupted"
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=60)
    return proc.returncode, stderr


@pytest.mark.slow
@pytest.mark.parametrize("command", ["collect", "pretrain"])
def test_ctrl_c_during_collect_or_pretrain_leaves_nothing(arm_erd_file, tmp_path, command):
    out = tmp_path / "out" / ("erd.npz" if command == "collect" else "m.pt")
    args = {"collect": ["collect", "--size", "200000", "--out", str(out)],
            "pretrain": ["pretrain", "--data", str(arm_erd_file), *SMALL, "--steps", "100000",
                         "--out", str(out)]}[command] + ["--params", _params(tmp_path)]
    started = time.time()
    code, stderr = _interrupt(args, lambda: time.time() - started > 4)
    assert code == 130 and "Traceback" not in stderr and "interrupted" in stderr, stderr
    assert not out.exists()
    assert not out.parent.exists() or not list(out.parent.glob(".*.tmp"))


@pytest.mark.slow
def test_ctrl_c_exits_130_keeps_the_checkpoint_and_resumes_exactly(arm_erd_file, tmp_path):
    params = _params(tmp_path)
    args = ["train", "--algo", "ddpg", "--data", str(arm_erd_file), *SMALL, "--steps", "3000",
            "--eval-interval", "100", "--checkpoint-interval", "200", "--params", params]
    full = tmp_path / "full"
    assert runner.invoke(app, args + ["--out", str(full)]).exit_code == 0
    cut = tmp_path / "cut"
    code, stderr = _interrupt(args + ["--out", str(cut)], (cut / "checkpoint.pt").exists)
    assert code == 130, stderr
    assert "Traceback" not in stderr and "interrupted" in stderr
    assert not (cut / "policy.pt").exists() and not (cut / "run.json").exists()
    assert not list(cut.glob("*.tmp")) and not list(cut.glob(".*.tmp"))
    r = runner.invoke(app, args + ["--out", str(cut), "--resume"])
    assert r.exit_code == 0, r.output
    assert (cut / "curve.csv").read_text() == (full / "curve.csv").read_text()


@pytest.mark.parametrize("args, code, match", [
    (["collect", "--env", "mars"], 2, "unknown env 'mars'"),
    (["collect", "--size", "0"], 2, "--size must be > 0"),
    (["pretrain", "--data", "{erd}", "--obs", "pixels"], 2, "unknown --obs 'pixels'"),
    (["pretrain", "--data", "{junk}"], 2, "unreadable ERD"),
    (["pretrain", "--data", "{erd}", "--size", "999999"], 2, "out of range"),
    (["pretrain", "--data", "{erd}", "--seeds", "2-1"], 2, "bad --seeds"),
    (["train", "--algo", "ppo", "--data", "{erd}"], 2, "--algo must be one of ddpg, mlddpg"),
    (["train", "--data", "{erd}", "--steps", "0"], 2, "must be > 0"),
    (["train", "--data", "{junk}", "--algo", "ddpg"], 2, "unreadable ERD"),
    (["eval", "{tmp}/nowhere"], 2, "no final policy"),
    (["eval", "{junkrun}"], 2, "unreadable policy file"),
    (["report", "--runs", "{tmp}/nowhere"], 2, "does not exist"),
    (["report", "--runs", "{tmp}/empty"], 2, "holds no runs"),
    (["train", "--params", "{tmp}/absent.yaml"], 2, "does not exist"),
    (["pretrain", "--data", "{erd}", "--objective", "telepathy"], 2, "unknown --objective"),
    (["export", "--minari", "me/x-v0", "--data", "{junk}"], 2, "unreadable ERD"),
    (["export", "--minari", "me/x-v0", "--data", "{erd}", "--obs", "pixels"], 2, "unknown --obs"),
    (["collect", "--minari", "nobody/nothing-v0"], 2, "not found locally"),
    (["export", "--minari", "armdata", "--data", "{erd}"], 2, "needs (namespace/)name-vN"),
])
def test_every_command_worst_inputs(arm_erd_file, tmp_path, args, code, match):
    (tmp_path / "junk.npz").write_bytes(b"PK\x03\x04 not really")
    (tmp_path / "junkrun").mkdir()
    (tmp_path / "junkrun" / "policy.pt").write_bytes(b"garbage")
    (tmp_path / "empty").mkdir()
    fill = {"{erd}": str(arm_erd_file), "{junk}": str(tmp_path / "junk.npz"),
            "{junkrun}": str(tmp_path / "junkrun"), "{tmp}": str(tmp_path)}
    args = [next((a.replace(k, v) for k, v in fill.items() if k in a), a) for a in args]
    if "--params" not in args:
        args += ["--params", _params(tmp_path)]
    def files():  # a run folder's empty .lock aside (common/folder_lock.py): nothing written
        return sorted(p.name for p in tmp_path.rglob("*") if p.name != ".lock")

    before = files()
    _fails(args, code, match=match)
    assert files() == before


def test_files_of_the_old_layout_fail_with_their_format_version(arm_erd_file, tmp_path):
    """policy.pt and checkpoint.pt of mlddpg before the run-identity change (no version key)."""
    run = tmp_path / "old"
    run.mkdir()
    torch.save({"format": "mlddpg-policy", "spec": {"env": "arm2"}}, run / "policy.pt")
    _fails(["eval", str(run), "--params", _params(tmp_path)], match="policy format version 1")
    torch.save({"format": "mlddpg-checkpoint", "spec": {}, "step": 5}, run / "checkpoint.pt")
    _fails(["train", "--algo", "ddpg", "--data", str(arm_erd_file), *SMALL, "--steps", "20",
            "--out", str(run), "--resume", "--params", _params(tmp_path)],
           match="checkpoint format version 1")


def test_help_shows_each_default_and_its_source(tmp_path, monkeypatch):
    """`--help` lists the default of the params file in effect (the built-in paper values when
    there is no ./params.yaml) and the choices of --obs, --algo and --env."""
    import importlib

    from mlddpg import cli
    from mlddpg.cli import help as clihelp

    def reload_cli():  # help texts are built when the command modules run: a fresh app
        clihelp._defaults.cache_clear()
        for name in ("app", "collect", "pretrain", "train", "evaluate", "report", "sweep"):
            importlib.reload(importlib.import_module(f"mlddpg.cli.{name}"))
        importlib.reload(cli)

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr("sys.argv", ["mlddpg", "train", "--help"])
    reload_cli()
    try:
        out = CliRunner().invoke(cli.app, ["train", "--help"], env={"COLUMNS": "300"}).output
        assert "(default 40000, built-in paper value; no ./params.yaml)" in out
        assert "ddpg | mlddpg | mlddpg-random" in out and "unrelated | redundant | state" in out
        (tmp_path / "mine.yaml").write_text("collect: {size: 1234}\n")
        monkeypatch.setattr("sys.argv", ["mlddpg", "collect", "--params", "mine.yaml", "--help"])
        reload_cli()
        out = CliRunner().invoke(cli.app, ["collect", "--params", "mine.yaml", "--help"],
                                 env={"COLUMNS": "300"}).output
        assert "(default 1234, from mine.yaml)" in out and "arm2 | octopus" in out
    finally:
        monkeypatch.undo()
        reload_cli()


@pytest.mark.parametrize("cell, match", [
    ("{name: r, algo: mlddpg, objective: reward, mode: frozen, model: ''}",
     "study cell r: model must be '-reward'"),
    ("{name: a, algo: mlddpg, objective: predictive, mode: auxiliary, model: ''}",
     "study cell a: mode must be frozen, or auxiliary with algo ddpg"),
    ("{name: x, algo: mlddpg, objective: telepathy, mode: frozen, model: ''}",
     "study cell x: unknown objective 'telepathy'"),
])
def test_a_study_cell_that_dvc_yaml_cannot_run_is_one_line(tmp_path, cell, match):
    """params study names each cell's model file for dvc.yaml; a cell whose file `mlddpg train`
    would not read (or that no learner can run) stops every command before it starts."""
    params = _params(tmp_path, f"study: {{cells: [{cell}]}}\n")
    _fails(["report", "--runs", str(tmp_path), "--params", params], match=match)


def test_a_benchmark_study_cell_needs_the_benchmarks_own_layer(tmp_path):
    cell = "{name: r, algo: mlddpg, objective: reward, mode: frozen, model: '-reward'}"
    params = _params(tmp_path, f"study: {{bench_cells: [{cell}]}}\n")
    _fails(["report", "--runs", str(tmp_path), "--params", params],
           match="study.bench_cells: r needs a layer pre-trained with another objective")
