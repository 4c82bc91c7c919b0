"""`mlddpg eval` (recording round trip) and `mlddpg report` on hand-computed runs."""

import contextlib
import json
import os
import socket
from pathlib import Path

import numpy as np
import pytest
import torch
from killing import ctrl_c_default
from typer.testing import CliRunner

from mlddpg.cli import app
from mlddpg.common.errors import DataError
from mlddpg.config.params import Params
from mlddpg.envs.make import make_builders
from mlddpg.evaluate import probe
from mlddpg.evaluate.rollout import zero_action_return
from mlddpg.learn.nets import Layer1
from mlddpg.report import stats
from mlddpg.runs.curve import CURVE_COLUMNS, read_curve

runner = CliRunner()

# ramp R_j, j = 1..20: normalised by 10 -> R_f = -0.2, tau_10 = 300, tau_90 = 700, tau_s = 600
RAMP = np.array([-10, -10, -9, -7, -5, -3] + [-2] * 14, dtype=float)
STEP_DDPG = {0: np.array([-10] * 5 + [-2] * 15, float), 1: np.array([-10] * 5 + [-4] * 15, float)}
STEP_MLDDPG = {0: RAMP + 1, 1: RAMP - 1}


def _write_run(root: Path, algo: str, curves: dict, size: int = 30000, lengths=None) -> Path:
    d = root / f"arm2-unrelated-{size}-{algo}"
    d.mkdir(parents=True)
    spec = {"env": "arm2", "algo": algo, "obs_type": "unrelated", "seeds": list(curves),
            "data": "unused.npz", "size": size, "status": "complete"}
    (d / "run.json").write_text(json.dumps(spec))
    rows = ["step,seed," + ",".join(CURVE_COLUMNS)]
    for seed, ret in curves.items():
        n = len(ret) if lengths is None else lengths[seed]
        for j in range(n):
            # final distance 0.1 * seed, Q overestimates the discounted return by 3, a quarter
            # of the actions beyond the actuator's limits, seed 1 ends on the task's terms from
            # the 19th evaluation on
            ended = float(seed == 1 and j >= 18)
            rows.append(f"{(j + 1) * 100},{seed},{ret[j]},0.0,{0.1 * (seed + 1)},{5.0},{2.0},0.25,"
                        f"{ended}")
    (d / "curve.csv").write_text("\n".join(rows) + "\n")
    return d


def test_report_reproduces_hand_computed_cells(tmp_path, params_file):
    runs = tmp_path / "runs"
    _write_run(runs, "ddpg", STEP_DDPG)
    _write_run(runs, "mlddpg", STEP_MLDDPG)
    out = tmp_path / "report"
    r = runner.invoke(app, ["report", "--runs", str(runs), "--out", str(out), "--no-probe",
                            "--params", str(params_file)])
    assert r.exit_code == 0, r.output
    m = json.loads((out / "metrics.json").read_text())["arm2"]["unrelated"]["30000"]
    d, ml = m["ddpg"], m["mlddpg"]
    # DDPG mean curve [-10]*5 + [-3]*15: R_f = -0.3, settles after evaluation 5, jumps at once
    assert d["final_return"] == pytest.approx(-0.3)
    assert d["settling_time"] == 500 and d["rise_time"] == 0
    assert ml["final_return"] == pytest.approx(-0.2)
    assert ml["rise_time"] == 400 and ml["settling_time"] == 600
    assert d["raw_final_return"] == pytest.approx(-3) and ml["raw_final_return"] == pytest.approx(-2)
    assert ml["raw_final_return_std"] == pytest.approx(np.sqrt(2))  # sample std of -1, -3
    assert d["limit_share"] == pytest.approx(0.25) and d["saturation_share"] == 0
    # the last 10 evaluations: seed 1 ended in 2 of them (0.2), seed 0 in none: mean 0.1;
    # at the last evaluation 1 of 2 seeds
    assert d["terminated_share"] == pytest.approx(0.1) and d["final_terminated_share"] == 0.5
    zero = zero_action_return("arm2", Params())
    assert ml["gain_over_zero_action"] == pytest.approx((-2 - zero) / abs(zero))
    assert d["final_distance"] == pytest.approx(0.15) and d["overestimation"] == pytest.approx(3.0)
    p = m["paired"]
    # raw finals: ML-DDPG (-1, -3) vs DDPG (-2, -4): +1 for both seeds; two pairs are below
    # n = 3, so the values stand in for an interval
    assert p["raw_final_return"]["mean"] == 1.0 and p["raw_final_return"]["values"] == [1.0, 1.0]
    assert p["raw_final_return"]["ci_low"] is None and p["raw_final_return"]["n"] == 2
    # each seed's own normalisation: ML-DDPG -1/9, -3/11 against DDPG -0.2, -0.4
    per_seed = np.array([-1 / 9 + 0.2, -3 / 11 + 0.4])
    assert p["final_return"]["mean"] == pytest.approx(per_seed.mean())
    assert p["final_return"]["values"] == pytest.approx(per_seed)
    # Table II's R_f on the seed-averaged curves: -0.2 - (-0.3), the same sign as per seed
    assert p["final_return"]["of_seed_averaged_curves"] == pytest.approx(0.1)
    assert not p["final_return"]["sign_differs"]
    md = (out / "report.md").read_text()
    assert "| arm2 | unrelated | 30K | ML-DDPG | 2 | 0.4 / 2.8 | 0.6 / 3.8 | -0.20 / -0.16 |" in md
    assert "| arm2 | unrelated | 30K | DDPG | 2 | 0.0 / 3 | 0.5 / 8.6 | -0.30 / -0.24 |" in md
    # below 3 pairs the paired cell lists the two differences, with n and "values" beside them
    assert "| arm2 | unrelated | 30K | 2, values (n < 3) | +1, +1 |" in md
    assert "| 2, t-interval |" not in md
    assert json.loads((out / "metrics.json").read_text())["arm2"]["unrelated"]["30000"]["paired"][
        "raw_final_return"]["method"] == "values (n < 3)"
    png = (out / "figures" / "fig3-arm2.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_learners_study_pairs_each_cell_with_the_paper_and_its_end_to_end_run(tmp_path, params_file):
    """Four runs on one ERD prefix, three seeds each, raw final returns by hand: every cell's
    paired differences to the paper's ML-DDPG and to its learner's end-to-end run, with the
    t-interval on three pairs."""
    runs = tmp_path / "runs"
    offsets = {("ddpg", "ddpg"): [-3, -4, -5], ("mlddpg", "ddpg"): [-2, -2, -2],
               ("ddpg", "td3bc"): [-1, -3, -2], ("mlddpg", "td3bc"): [0, -1, 1]}
    for (algo, learner_name), c in offsets.items():
        d = _write_run(runs / learner_name, algo, {s: RAMP + c[s] for s in range(3)})
        spec = json.loads((d / "run.json").read_text()) | {"learner": learner_name}
        (d / "run.json").write_text(json.dumps(spec))
    out = tmp_path / "report"
    r = runner.invoke(app, ["report", "--runs", f"{runs / 'ddpg'},{runs / 'td3bc'}", "--out", str(out),
                            "--no-probe", "--params", str(params_file)])
    assert r.exit_code == 0, r.output
    study = json.loads((out / "metrics.json").read_text())["study"]["arm2"]["unrelated"]["30000"]
    assert set(study) == {"ddpg", "mlddpg", "ddpg+td3bc", "mlddpg+td3bc"}
    half = stats.t_quantile(0.95, 2) / np.sqrt(3)   # the differences below have sample std 1
    # raw finals (the ramp ends at -2): TD3+BC on the predictive layer (-2, -3, -1), the paper's
    # ML-DDPG (-4, -4, -4), TD3+BC end to end (-3, -5, -4): +2, +1, +3 and +1, +2, +3 by seed
    vs_paper = study["mlddpg+td3bc"]["vs_paper"]["raw_final_return"]
    assert vs_paper["mean"] == pytest.approx(2.0) and vs_paper["n"] == 3
    assert (vs_paper["ci_low"], vs_paper["ci_high"]) == pytest.approx((2 - half, 2 + half))
    vs_e2e = study["mlddpg+td3bc"]["vs_end_to_end"]["raw_final_return"]
    assert vs_e2e["mean"] == pytest.approx(2.0)
    assert (vs_e2e["ci_low"], vs_e2e["ci_high"]) == pytest.approx((2 - half, 2 + half))
    # TD3+BC end to end against the paper: (+1, -1, 0); no pair with itself
    assert study["ddpg+td3bc"]["vs_paper"]["raw_final_return"]["mean"] == pytest.approx(0.0)
    assert study["ddpg+td3bc"]["vs_end_to_end"] is None and study["mlddpg"]["vs_paper"] is None
    # DDPG on the predictive layer against DDPG end to end: (+1, +2, +3)
    assert study["mlddpg"]["vs_end_to_end"]["raw_final_return"]["mean"] == pytest.approx(2.0)
    md = (out / "report.md").read_text()
    assert "## Learners under each layer 1" in md
    assert "| arm2 | unrelated | 30K | TD3+BC | predictive, frozen | -2.0 +- 1.0 | +2 [-0.484, +4.48] |" in md
    assert "| arm2 | unrelated | 30K | TD3+BC | end to end | -4.0 +- 1.0 | +0 [-2.48, +2.48] |" in md


def test_curves_before_the_newer_columns_read_with_nan(tmp_path):
    """curve.csv files written before limit_share and terminated_share existed still read
    (those columns NaN)."""
    f = tmp_path / "curve.csv"
    f.write_text("step,seed,return,saturation_share,final_distance,mean_q,discounted_return\n"
                 "100,0,-5,0.1,0.3,2,1\n200,0,-4,0.0,0.2,2,1\n")
    steps, seeds, cols = read_curve(f)
    assert seeds == [0] and list(steps) == [100, 200] and list(cols["return"][0]) == [-5, -4]
    assert np.isnan(cols["limit_share"]).all() and cols["saturation_share"][0, 0] == 0.1
    f.write_text("step,seed,return,saturation_share,final_distance,mean_q,discounted_return,"
                 "limit_share\n100,0,-5,0.1,0.3,2,1,0.5\n")
    _, _, cols = read_curve(f)
    assert cols["limit_share"][0, 0] == 0.5 and np.isnan(cols["terminated_share"]).all()
    f.write_text("step,seed,return,saturation_share,final_distance,mean_q,discounted_return\n"
                 "100,0,-5,0.1,0.3,2,1,0.5\n")
    with pytest.raises(DataError, match="rows must have 7 cells"):
        read_curve(f)


def test_paired_bootstrap_interval_covers_the_mean():
    rng = np.random.default_rng(1)
    diff = rng.normal(2.0, 1.0, size=10)
    mean, lo, hi = stats.paired_bootstrap(diff, np.random.default_rng(0), samples=4000)
    assert mean == pytest.approx(diff.mean())
    se = diff.std(ddof=1) / np.sqrt(len(diff))
    assert lo < mean < hi and hi - lo == pytest.approx(2 * 1.96 * se, rel=0.3)


@pytest.mark.parametrize("case", ["no_curve", "ragged", "empty", "short", "garbled"])
def test_report_bad_input_exit_2_nothing_lost(tmp_path, case, params_file):
    runs = tmp_path / "runs"
    runs.mkdir()
    if case == "no_curve":
        (_write_run(runs, "ddpg", STEP_DDPG) / "curve.csv").unlink()
        msg = "has no curve.csv"
    elif case == "ragged":
        _write_run(runs, "ddpg", STEP_DDPG, lengths={0: 20, 1: 15})
        msg = "different lengths across seeds"
    elif case == "short":  # 5 evaluations cannot span the final 1000 steps
        _write_run(runs, "ddpg", {0: STEP_DDPG[0][:5]})
        msg = "fewer than the 10 that"
    elif case == "garbled":
        d = _write_run(runs, "ddpg", STEP_DDPG)
        (d / "curve.csv").write_text((d / "curve.csv").read_text() + "300,0,oops,0,0,0,0\n")
        msg = "non-numeric"
    else:
        msg = "holds no runs"
    out = tmp_path / "report"
    out.mkdir()
    (out / "report.md").write_text("earlier report")
    r = runner.invoke(app, ["report", "--runs", str(runs), "--out", str(out), "--no-probe",
                            "--params", str(params_file)])
    assert r.exit_code == 2, r.output
    assert msg in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert (out / "report.md").read_text() == "earlier report"
    assert sorted(p.name for p in out.iterdir()) == ["report.md"]
    if case == "short":  # the line names the flag, and the flag makes the same runs report
        assert "--final-steps N" in r.stderr
        r = runner.invoke(app, ["report", "--runs", str(runs), "--out", str(out), "--no-probe",
                                "--final-steps", "200", "--params", str(params_file)])
        assert r.exit_code == 0, r.output
        assert "c = 200 steps" in (out / "report.md").read_text()


def test_report_reads_a_run_folders_own_eval_and_names_runs_without_one(tmp_path, params_file):
    """`mlddpg eval RUN` writes RUN/eval.json; the report uses it where --evals has none, and
    names the runs it shows without a final evaluation."""
    runs = tmp_path / "runs"
    ml = _write_run(runs, "mlddpg", STEP_MLDDPG)
    _write_run(runs, "ddpg", STEP_DDPG)
    ev = {"run": str(ml), "env": "arm2", "obs_type": "unrelated", "size": 30000, "algo": "mlddpg",
          "seeds": [{"seed": 0, "return": -150.0, "final_distance": 0.05},
                    {"seed": 1, "return": -170.0, "final_distance": 0.07}]}
    (ml / "eval.json").write_text(json.dumps(ev))
    out = tmp_path / "report"
    r = runner.invoke(app, ["report", "--runs", str(runs), "--out", str(out), "--no-probe",
                            "--evals", str(tmp_path / "none"), "--params", str(params_file)])
    assert r.exit_code == 0, r.output
    md = (out / "report.md").read_text()
    assert "| arm2 | unrelated | 30K | ML-DDPG | 2 | -160.0 (-170.0, -150.0) | 0.060 |" in md
    assert "No final evaluation (`mlddpg eval RUN`, or report.evals) for: arm2-unrelated-30000-ddpg." in md


def _layer_reading(index, obs_dim: int, bias: float) -> Layer1:
    layer = Layer1(1, obs_dim, 100, [torch.Generator().manual_seed(3)], False, 0.01)
    with torch.no_grad():
        w = torch.zeros(obs_dim, 100)
        w[list(index)] = torch.randn(len(index), 100, generator=torch.Generator().manual_seed(4))
        layer.linear.weight.copy_(w.unsqueeze(0))
        layer.linear.bias.fill_(bias)
    return layer.eval()


def test_probe_recovers_a_linear_state_and_not_noise(arm_erd):
    obs, _ = arm_erd.obs("unrelated")
    state = arm_erd.arrays["state"]
    b = make_builders("arm2", Params())["unrelated"]
    noise = list(range(b.core_dim, b.core_dim + b.n_noise))
    informative = [i for i in range(b.dim) if i not in noise]  # theta, thetadot, p_ref = the state
    x = torch.from_numpy(np.asarray(obs, np.float32)).unsqueeze(0)
    with torch.no_grad():
        # a large bias keeps every ReLU active: the features are an affine map of the state
        linear = _layer_reading(informative, b.dim, 100.0)(x)[0].numpy().astype(np.float64)
        noisy = _layer_reading(noise, b.dim, 100.0)(x)[0].numpy().astype(np.float64)
    assert probe.r_squared(linear, state).min() > 0.999
    assert abs(probe.r_squared(noisy, state)).max() < 0.15  # nothing beyond chance
    assert probe.input_weight_share(_layer_reading(informative, b.dim, 0.0), noise)[0] == 0
    assert probe.input_weight_share(_layer_reading(noise, b.dim, 0.0), noise)[0] == pytest.approx(1)


@pytest.fixture(scope="module")
def trained_run(arm_erd_file, tmp_path_factory, params_file):
    run = tmp_path_factory.mktemp("eval") / "run"
    r = runner.invoke(app, ["train", "--algo", "ddpg", "--obs", "unrelated", "--data", str(arm_erd_file),
                            "--size", "2000", "--seeds", "0-1", "--steps", "100", "--eval-interval", "50",
                            "--out", str(run), "--params", str(params_file)])
    assert r.exit_code == 0, r.output
    return run


def test_eval_recording_round_trip(trained_run, tmp_path, params_file):
    from rerun.chunk import RrdReader

    rrd = tmp_path / "rec" / "episode.rrd"
    r = runner.invoke(app, ["eval", str(trained_run), "--rrd", str(rrd), "--out", str(tmp_path),
                            "--params", str(params_file)])
    assert r.exit_code == 0, r.output
    rows: dict[str, int] = {}
    timelines: dict[str, list] = {}
    for chunk in RrdReader(rrd).stream():
        if not chunk.is_static:
            rows[chunk.entity_path] = rows.get(chunk.entity_path, 0) + chunk.num_rows
            timelines[chunk.entity_path] = sorted(chunk.timeline_names)
    t = Params().arm2.episode_steps
    for seed in (0, 1):
        for name in ("joints/angle", "joints/velocity", "tip/x", "tip/y", "arm/links", "arm/reference"):
            assert rows[f"/seed_{seed}/{name}"] == t + 1, name
        for name in ("action", "control", "reward", "learned_state"):
            assert rows[f"/seed_{seed}/{name}"] == t, name
    assert timelines["/seed_0/action"] == ["step", "time"]
    assert len(RrdReader(rrd).blueprints()) == 1
    result = json.loads((tmp_path / "eval.json").read_text())
    # the final policy is the one evaluated at the last step of the curve, on the same episode
    curve = read_curve(trained_run / "curve.csv")[2]["return"][:, -1]
    np.testing.assert_allclose([s["return"] for s in result["seeds"]], curve, rtol=1e-6)
    assert result["zero_action_return"] == pytest.approx(zero_action_return("arm2", Params()))
    assert (tmp_path / "fig4.png").read_bytes()[:4] == b"\x89PNG"
    # the recording's time series as a PNG beside it: one row per entity the recording plots
    png = (rrd.parent / "episode.png").read_bytes()
    width, height = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
    entities = ("joints/angle", "joints/velocity", "tip/x", "tip/y", "action", "control",
                "reward", "learned_state")
    assert png[:4] == b"\x89PNG" and (width, height) == (7 * 110, round(len(entities) * 1.8 * 110))
    assert result["recording_png"] == str(rrd.parent / "episode.png")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_view_serves_the_recording_over_http_and_stops_on_ctrl_c(trained_run, tmp_path, params_file):
    import signal
    import subprocess
    import sys
    import time
    import urllib.request

    r = runner.invoke(app, ["eval", str(trained_run), "--out", str(tmp_path), "--params", str(params_file)])
    assert r.exit_code == 0, r.output
    web, grpc = _free_port(), _free_port()
    proc = subprocess.Popen([sys.executable, "-m", "mlddpg", "view", str(tmp_path / "eval.rrd"),
                             "--port", str(web), "--grpc-port", str(grpc)],
                            stderr=subprocess.PIPE, text=True, start_new_session=True,
                            preexec_fn=ctrl_c_default)
    try:
        page, t0 = None, time.time()
        while page is None and time.time() - t0 < 60 and proc.poll() is None:
            try:
                page = urllib.request.urlopen(f"http://127.0.0.1:{web}/", timeout=2).read().decode()
            except OSError:
                time.sleep(0.2)
        assert page is not None and "Rerun" in page, proc.poll()
        proc.send_signal(signal.SIGINT)
        _, stderr = proc.communicate(timeout=30)
    finally:  # a failed check must not leave the viewer (a child of `mlddpg view`) running
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 0, stderr
    assert f"http://localhost:{web}/?url=rerun%2Bhttp%3A%2F%2Flocalhost%3A{grpc}%2Fproxy" in stderr
    assert f"ssh -L {web}:localhost:{web} -L {grpc}:localhost:{grpc}" in stderr
    with socket.socket() as s:  # a taken port: one line, exit 2
        s.bind(("127.0.0.1", 0))
        s.listen()
        taken = s.getsockname()[1]
        r = runner.invoke(app, ["view", str(tmp_path / "eval.rrd"), "--port", str(taken)])
    assert r.exit_code == 2 and f"cannot listen on 127.0.0.1:{taken}" in r.stderr, r.output


def test_eval_bad_recording_path_exit_2(trained_run, tmp_path, params_file):
    defaults = ["--params", str(params_file)]
    blocker = tmp_path / "file"
    blocker.write_text("x")
    r = runner.invoke(app, ["eval", str(trained_run), "--rrd", str(blocker / "a.rrd"),
                            "--out", str(tmp_path), *defaults])
    assert r.exit_code == 2 and "cannot create folder" in r.stderr, r.output
    assert not (tmp_path / "eval.json").exists() and blocker.read_text() == "x"
    r = runner.invoke(app, ["eval", str(trained_run), "--rrd", str(tmp_path), "--out", str(tmp_path),
                            *defaults])
    assert r.exit_code == 2 and "is a folder" in r.stderr, r.output
    r = runner.invoke(app, ["eval", str(tmp_path / "nowhere"), *defaults])
    assert r.exit_code == 2 and "no final policy" in r.stderr


def test_probe_fits_do_not_depend_on_the_machine_s_thread_settings():
    """The report's least-squares fits give the same digits whatever OMP_NUM_THREADS says
    (Ray sets it per task; `dvc repro` leaves the machine's): imported before numpy, as every
    command imports it, mlddpg runs numpy's BLAS on one thread unless OPENBLAS_NUM_THREADS is set."""
    import subprocess
    import sys

    code = ("from mlddpg.evaluate.probe import few_sample_r2, r_squared; import numpy as np; "
            "g = np.random.default_rng(0); x = g.standard_normal((600, 101)); "
            "y = x[:, :6] + g.standard_normal((600, 6)); "
            "print(repr(few_sample_r2(x, y).tolist()), repr(r_squared(x, y).tolist()))")
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    out = {subprocess.run([sys.executable, "-c", code], env=env | {"OMP_NUM_THREADS": t},
                          capture_output=True, text=True, check=True).stdout for t in ("1", "2")}
    assert len(out) == 1, out


def test_report_pairs_only_like_with_like_and_leaves_out_what_it_cannot_read(tmp_path, params_file):
    runs = tmp_path / "runs"
    _write_run(runs, "ddpg", STEP_DDPG)
    # ML-DDPG ran 3,000 steps (30 evaluations) where DDPG ran 2,000: not a pair
    _write_run(runs, "mlddpg", {s: np.concatenate([c, np.full(10, -2.0)]) for s, c in STEP_MLDDPG.items()})
    _write_run(runs, "ddpg", {0: STEP_DDPG[0][:5]}, size=15000)          # too short: left out
    (_write_run(runs, "mlddpg", STEP_MLDDPG, size=90000) / "run.json").write_text("{oops")
    out = tmp_path / "report"
    r = runner.invoke(app, ["report", "--runs", str(runs), "--out", str(out), "--no-probe",
                            "--params", str(params_file)])
    assert r.exit_code == 0, r.output
    md = (out / "report.md").read_text()
    assert "Not paired, the two runs differ: arm2 unrelated 30K (steps 3000 against 2000)." in md
    assert "- " + str(runs / "arm2-unrelated-15000-ddpg") + ": " in md and "fewer than the 10" in md
    assert str(runs / "arm2-unrelated-90000-mlddpg" / "run.json") + ": unreadable JSON" in md
    m = json.loads((out / "metrics.json").read_text())
    assert "paired" not in m["arm2"]["unrelated"]["30000"] and len(m["left_out"]) == 2
    assert set(m["arm2"]["unrelated"]) == {"30000"}
    assert r.stderr.count("left out: ") == 2
    # seeds that differ are not a pair either
    numbers = {"ddpg": stats.RunNumbers.from_json({"seeds": [0, 1], "protocol": {"steps": 10}}),
               "mlddpg": stats.RunNumbers.from_json({"seeds": [0, 2], "protocol": {"steps": 10}})}
    assert stats.unlike(numbers["mlddpg"], numbers["ddpg"]) == "seeds [0, 2] against [0, 1]"
