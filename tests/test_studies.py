"""The studies' numeric cores (mlddpg/report/studies/) on hand-written fixture numbers with
answers computed by hand, and each table script of studies/ on a fixture folder (or on the
committed docs/results inputs it reads), one line of its output checked.

The t quantile used throughout: t_{2, 0.975} = 4.302653 (df 2, two-sided 95%), so a 3-seed
interval is mean +- 4.302653 s / sqrt(3) = mean +- 2.484138 s."""

import json
import runpy
import sys
from pathlib import Path

import numpy as np
import pytest

from mlddpg.common.schema import to_dict
from mlddpg.config.params import Params
from mlddpg.envs.make import plant_config
from mlddpg.report.studies import fidelity, fqe_study, octopus, online_study, penalty, results
from mlddpg.runs.curve import CURVE_COLUMNS
from mlddpg.runs.folders import RunData

ROOT = Path(__file__).resolve().parents[1]
HALF_3 = 4.302653 / np.sqrt(3)          # the 3-seed t half-width per unit of s
# RAMP: normalised by 10, tau_10 = 300, tau_90 = 700 (rise 400), tau_s = 600 (the last
# |R_j - R_f| >= 0.05 * 0.2 is j = 6); STEP: one jump at j = 6, rise 0, tau_s = 500
RAMP = np.array([-10, -10, -9, -7, -5, -3] + [-2] * 14, dtype=float)
STEP = np.array([-10] * 5 + [-4] * 15, dtype=float)


def _curve(returns: np.ndarray, **cols) -> dict:
    """Curve columns of one seed: ``returns``, Q 5 and realised G 2 (overestimation 3), the
    other columns 0 unless given."""
    n = len(returns)
    base = {c: np.zeros(n) for c in CURVE_COLUMNS} | {"mean_q": np.full(n, 5.0),
                                                      "discounted_return": np.full(n, 2.0)}
    return base | {"return": returns} | {k: np.asarray(v, float) for k, v in cols.items()}


def _run_data(spec: dict, seeds: dict[int, dict], interval: int = 100) -> RunData:
    n = len(next(iter(seeds.values()))["return"])
    curve = {c: np.stack([s[c] for s in seeds.values()]) for c in CURVE_COLUMNS}
    return RunData(Path("/fixture") / spec["algo"], spec | {"seeds": list(seeds)},
                   np.arange(1, n + 1) * interval, curve)


def _write_run(root: Path, env: str, obs: str, size: int, algo: str, seeds: dict[int, dict],
               plant: dict | None = None) -> Path:
    """A finished run folder: run.json and curve.csv (one evaluation every 100 steps)."""
    d = root / f"{env}-{obs}-{size}-{algo}"
    d.mkdir(parents=True)
    spec = {"env": env, "algo": algo, "obs_type": obs, "seeds": list(seeds), "data": "unused.npz",
            "size": size, "status": "complete"} | ({"plant": plant} if plant else {})
    (d / "run.json").write_text(json.dumps(spec))
    rows = ["step,seed," + ",".join(CURVE_COLUMNS)]
    for seed, cols in seeds.items():
        for j in range(len(cols["return"])):
            rows.append(f"{(j + 1) * 100},{seed}," + ",".join(repr(float(cols[c][j])) for c in CURVE_COLUMNS))
    (d / "curve.csv").write_text("\n".join(rows) + "\n")
    return d


def _script(monkeypatch, capsys, path: str, *args: str) -> str:
    """Run studies/``path`` as its command line would, in this process; its stdout."""
    monkeypatch.setattr(sys, "argv", [path, *args])
    runpy.run_path(str(ROOT / "studies" / path), run_name="__main__")
    return capsys.readouterr().out


# --- fidelity ------------------------------------------------------------------------------

def test_base_of_and_episode_steps():
    assert fidelity.base_of("abl-tau", "arm2") == "abl-defaults"
    assert fidelity.base_of("octo-abl-x", "octopus") == "octo-abl-defaults"
    assert fidelity.base_of("octo-ou", "octopus") == "octo-defaults"
    assert fidelity.base_of("foo", "Pendulum-v1") == ""
    assert fidelity.episode_steps({"episode_seconds": 20.0, "control_dt": 0.04}) == 500   # 20 / 0.04
    assert fidelity.episode_steps({}) == 1000


def test_run_summary_hand_computed():
    # seed 0: RAMP x 50, seed 1: STEP x 50 with -200 after the jump; no plant: 1000 steps, scale 1
    seeds = {0: _curve(RAMP * 50), 1: _curve(np.array([-500.0] * 5 + [-200.0] * 15))}
    s = fidelity.run_summary(_run_data({"env": "arm2", "algo": "ddpg", "obs_type": "unrelated",
                                        "size": 30000}, seeds))
    # the final window is 1000 steps = 10 evaluations: -100 and -200
    np.testing.assert_allclose(s["raw"], [-100.0, -200.0])
    assert s["worst"] == -500.0                       # the seed-mean curve's first evaluation
    assert s["q_over_g"] == pytest.approx(2.5)        # 5 / 2
    np.testing.assert_allclose(s["rise"], [400.0, 0.0])
    np.testing.assert_allclose(s["settle"], [600.0, 500.0])
    # seed-mean curve: -500, -500, -475, -425, -375, -175, then -150; its 10-evaluation means
    # from index 0: -305, -270, -235, -202.5, -175 -> -500 and -400 at step 1000 (index 0 + 10),
    # -300 at 1100, -200 at 1400
    assert s["reach"] == [1000.0, 1000.0, 1100.0, 1400.0]


def _summary(raw, rise=(0.0, 0.0, 0.0), settle=(0.0, 0.0, 0.0), seeds=(0, 1, 2)) -> dict:
    return {"seeds": list(seeds), "raw": np.asarray(raw, float), "rise": np.asarray(rise, float),
            "settle": np.asarray(settle, float), "worst": -1.0, "q_over_g": 1.0, "reach": []}


def test_change_is_the_paired_t_interval():
    # differences 1, 2, 3: mean 2, s = 1 -> 2 -+ 2.484138
    m = fidelity.change(_summary([1, 2, 6]), _summary([0, 0, 3]), "raw", None, 0)
    assert (m["mean"], m["n"], m["method"]) == (2.0, 3, "t-interval")
    assert m["ci_low"] == pytest.approx(2 - HALF_3, abs=1e-5)
    assert m["ci_high"] == pytest.approx(2 + HALF_3, abs=1e-5)


def test_defaults_change_per_number_and_when_none():
    key = ("arm2", "unrelated", 30000)
    runs = {"arm-defaults": {(key, "ddpg"): _summary([0, 0, 3], rise=[1000] * 3, settle=[5000, 5000, 5000])},
            "arm-x": {(key, "ddpg"): _summary([1, 2, 6], rise=[2000, 3000, 4000], settle=[5000, 6000, 4000])},
            "arm-y": {(key, "ddpg"): _summary([1, 2], seeds=(0, 1))}}
    raw, rise, settle = fidelity.defaults_change(runs, "arm-x", key, "ddpg", samples=100)
    assert raw["mean"] == 2.0 and rise["mean"] == 2.0      # rise: (1, 2, 3) thousand steps
    assert rise["ci_high"] == pytest.approx(2 + HALF_3, abs=1e-5)
    # settle differences 0, 1, -1 thousand: mean 0, s = 1
    assert settle["mean"] == 0.0 and settle["ci_low"] == pytest.approx(-HALF_3, abs=1e-5)
    assert fidelity.defaults_change(runs, "arm-defaults", key, "ddpg") is None   # itself
    assert fidelity.defaults_change(runs, "arm-y", key, "ddpg") is None          # other seeds


K15, K30 = ("arm2", "unrelated", 15000), ("arm2", "unrelated", 30000)
D15, M15, D30, M30 = (K15, "ddpg"), (K15, "mlddpg"), (K30, "ddpg"), (K30, "mlddpg")
ERD_RAW = {  # ERD -> (key, algo) -> two seeds' raw final returns
    "erd-a": {D15: [1, 3], M15: [2, 4], D30: [2, 4], M30: [4, 6]},
    "erd-b": {D15: [0, 0], M15: [2, 2], D30: [1, 1], M30: [4, 4]},
    "erd-c": {D15: [5, 5], M15: [8, 8], D30: [5, 7], M30: [9, 11]},
}


def _erd_runs() -> dict:
    return {n: {k: {"raw": np.asarray(v, float)} for k, v in by.items()} for n, by in ERD_RAW.items()} \
        | {"arm-defaults": {}}


def test_erd_differences_over_erds():
    runs = _erd_runs()
    erds = fidelity.erd_names(runs)
    assert erds == ["erd-a", "erd-b", "erd-c"]
    keys, raw = fidelity.erd_raw(runs, erds)
    assert keys == [K15, K30]
    diffs = fidelity.erd_differences(raw, erds, K15)
    np.testing.assert_allclose(np.concatenate(diffs), [1, 1, 2, 2, 3, 3])
    h = fidelity.over_erds(diffs, "test", samples=2000)
    # ERD means 1, 2, 3: mean 2, the t-interval over them 2 -+ 2.484138; inside each ERD the
    # seeds agree, so every bootstrap mean is a mean of three of 1, 2, 3: within [1, 3]
    assert (h["mean"], h["n"], h["groups"]) == (2.0, 6, 3)
    assert h["over_groups"]["ci_low"] == pytest.approx(2 - HALF_3, abs=1e-5)
    assert 1.0 <= h["ci_low"] <= 2.0 <= h["ci_high"] <= 3.0


def test_erd_trend_levels_and_changes():
    runs = _erd_runs()
    erds = fidelity.erd_names(runs)
    keys, raw = fidelity.erd_raw(runs, erds)
    (s15, level15, none), (s30, level30, step) = fidelity.erd_trend(raw, erds, keys, "ddpg", 500)
    assert (s15, s30, none) == (15000, 30000, None)
    assert level15["group_means"] == [2.0, 0.0, 5.0] and level15["mean"] == pytest.approx(7 / 3)
    assert level30["group_means"] == [3.0, 1.0, 6.0]
    # 30K - 15K per ERD: (1, 1), (1, 1), (0, 2): every ERD mean 1, s = 0
    assert step["group_means"] == [1.0, 1.0, 1.0]
    assert step["over_groups"]["ci_low"] == step["over_groups"]["ci_high"] == 1.0


def test_arm_exploration():
    state = np.array([[0.6, 0.0], [-0.6, 1.0], [0.0, 0.0], [0.0, 2.0]])
    action = np.array([[1.0, 2.0], [-1.0, -2.0], [1.0, 2.0], [-1.0, -2.0]])
    d = fidelity.arm_exploration(state, action)
    # theta_1: mean 0, variance (0.36 + 0.36) / 4 = 0.18; two of four beyond 0.5 rad; action
    # std 1 and 2, so the limit 1 is 1 / 1.5 mean std
    assert d["theta1_std"] == pytest.approx(np.sqrt(0.18))
    assert d["theta1_beyond_0.5"] == 0.5
    assert d["action_std"] == [1.0, 2.0] and d["limit_in_std"] == pytest.approx(2 / 3)


def test_octopus_exploration():
    arrays = {"episode": np.array([0, 0, 1, 1]), "terminated": np.array([False, True, False, False]),
              "reward": np.array([-3.0, 10.0, -2.5, -4.0]),
              "action": np.array([[0.0, 0.5], [1.0, 0.5], [0.25, 0.75], [0.5, 0.5]])}
    d = fidelity.octopus_exploration(arrays)
    # D = -2 - r off the touch: 1.0, (touch) 0, 0.5, 2.0; episode 0 touched, 1 did not;
    # nearest per episode 0 and 0.5; activations: mean 0.5, variance 0.625 / 8; two at a bound
    assert (d["episodes"], d["touch_share"]) == (2, 0.5)
    assert (d["nearest_median"], d["nearest_min"]) == (0.25, 0.0)
    assert (d["steps_within_1m"], d["steps_within_1.5m"]) == (0.5, 0.75)
    assert d["activation_mean"] == 0.5 and d["activation_std"] == pytest.approx(np.sqrt(0.078125))
    assert d["at_bounds"] == 0.25


# --- octopus claims ------------------------------------------------------------------------

def test_first_touch_and_touch_share():
    assert octopus.first_touch_step(np.array([100, 200, 300]), np.array([0.0, 0.5, 1.0])) == 200
    assert octopus.first_touch_step(np.array([100, 200]), np.zeros(2)) is None
    ended = np.array([1.0, 1.0] + [0.0] * 6 + [1.0] * 4)       # 4 of the last 10 touched
    assert octopus.final_touch_share(ended) == pytest.approx(0.4)
    assert octopus.actions_to_touch({"steps": 15, "terminated": True}, 5) == 10.0
    assert octopus.actions_to_touch({"steps": 15, "terminated": False}) is None
    assert octopus.actions_to_touch(None) is None


OCTO_EVAL = {"run": "x", "env": "octopus", "obs_type": "unrelated", "size": 90000, "algo": "ddpg",
             "seeds": [{"seed": s, "steps": n, "terminated": True, "saturation_share": 0.1 * s,
                        "max_abs_action": 4.0 + s} for s, n in ((0, 14), (1, 16), (2, 18))],
             "generalisation": {"random_actions": 20,
                                "seeds": [{"seed": 0, "steps": 32, "terminated": True},
                                          {"seed": 1, "steps": 70, "terminated": False},
                                          {"seed": 2, "steps": 40, "terminated": True}]}}
OCTO_TOUCH = {0: [0, 0, 1, 1], 1: [0, 1, 1, 1], 2: [0, 0, 0, 0]}   # terminated share per evaluation


def test_run_claims_hand_computed():
    seeds = {s: _curve(np.full(4, -100.0), terminated_share=t) for s, t in OCTO_TOUCH.items()}
    c = octopus.run_claims(_run_data({"env": "octopus", "algo": "ddpg", "obs_type": "unrelated",
                                      "size": 90000}, seeds), OCTO_EVAL)
    # final: 14, 16, 18 actions: mean 16, s = 2 -> 16 -+ 2 * 2.484138
    assert c["final"] == [14.0, 16.0, 18.0] and c["final_interval"]["mean"] == 16.0
    assert c["final_interval"]["ci_high"] == pytest.approx(16 + 2 * HALF_3, abs=1e-5)
    # after 20 random actions: 12, no touch, 20 -> two values, no interval
    assert c["after"] == [12.0, None, 20.0]
    assert c["after_interval"]["values"] == [12.0, 20.0] and c["after_interval"]["ci_low"] is None
    assert c["first"] == [300, 200] and c["first_interval"]["mean"] == 250.0   # seed 2 never
    assert octopus.run_claims(_run_data({"env": "octopus", "algo": "ddpg", "obs_type": "unrelated",
                                         "size": 90000}, seeds), None)["final"] == [None] * 3


# --- penalty, FQE, online, results ---------------------------------------------------------

def test_beyond_bound():
    a = np.array([[[0.0, 6.0], [-7.0, 1.0]], [[5.0, -5.0], [2.0, 3.0]]])   # 2 seeds x 2 states x 2
    assert penalty.beyond_bound(a, 5.0) == {"share": 0.25, "max_abs": 7.0}   # 6 and 7 of 8; 5 is not beyond


def test_snapshot_gaps():
    doc = {"policies": [{"name": "s1", "value_mean": 3.5, "truth_mean": 2.0},
                        {"name": "s2", "value_mean": 1.0, "truth_mean": None}]}
    assert fqe_study.snapshot_gaps(doc) == [{"name": "s1", "value": 3.5, "truth": 2.0, "gap": 1.5},
                                            {"name": "s2", "value": 1.0, "truth": None, "gap": None}]


ONLINE = {"arm2": {"redundant": {"30000": {"ddpg": {"r": 1}}},
                   "unrelated": {"30000": {"mlddpg": {"r": 2}},
                                 "15000": {"ddpg": {"r": 3}, "mlddpg": {"r": 4}}}},
          "online": {"arm2": {"unrelated": {"online/ddpg": {"r": 5}, "replay/mlddpg": {"r": 6},
                                            "paired": {"online/mlddpg - online/ddpg": {"n_pairs": 3}}}}}}


def test_online_rows_and_comparisons():
    assert online_study.observation_types(ONLINE, "arm2") == ["unrelated", "redundant"]
    assert online_study.offline_cells(ONLINE, "arm2", "unrelated") == [
        (15000, "ddpg", {"r": 3}), (15000, "mlddpg", {"r": 4}), (30000, "mlddpg", {"r": 2})]
    assert online_study.online_cells(ONLINE, "arm2", "unrelated") == [
        ("online", "ddpg", {"r": 5}), ("replay", "mlddpg", {"r": 6})]
    assert online_study.online_cells(ONLINE, "arm2", "redundant") == []
    assert online_study.comparisons(ONLINE, "arm2") == [
        ("unrelated", ("online", "mlddpg"), ("online", "ddpg"), {"n_pairs": 3})]


def test_results_settings_previous_paper_and_headline():
    now = {"octopus": {"unrelated": {"90000": "o"}},
           "arm2": {"redundant": {"15000": "r"}, "unrelated": {"90000": "u90", "15000": "u15"}},
           "headline_percentages": {"unrelated": {k: {"final_performance": v, "rise": None, "settling": 1.0}
                                                  for k, v in (("ours", 10.0), ("paper_table", 20.0),
                                                               ("paper_stated", 30.0))}}}
    assert [s[:3] for s in results.settings(now)] == [
        ("arm2", "unrelated", 15000), ("arm2", "unrelated", 90000), ("arm2", "redundant", 15000),
        ("octopus", "unrelated", 90000)]
    assert results.previous(now, "arm2", "unrelated", 90000) == "u90"
    assert results.previous(now, "arm2", "redundant", 30000) == {}
    assert results.paper_cells("arm2", "unrelated", 30000, "mlddpg") == (2.8, 3.8, -0.16)
    assert results.paper_cells("octopus", "unrelated", 90000, "ddpg") is None
    assert results.headline_rows(now) == [("unrelated", "final_performance", [10.0, 20.0, 30.0]),
                                          ("unrelated", "rise", [None, None, None]),
                                          ("unrelated", "settling", [1.0, 1.0, 1.0])]


# --- the scripts ---------------------------------------------------------------------------

def test_results_tables_on_the_committed_reports(monkeypatch, capsys):
    out = _script(monkeypatch, capsys, "results/results_tables.py", str(ROOT / "docs/results/metrics.json"),
                  str(ROOT / "docs/results/previous/metrics.json"))
    assert out.startswith("### Table II\n")
    assert "| o_unrelated | final performance | " in out and "### Headline" in out


def test_online_table_on_the_committed_report(monkeypatch, capsys):
    out = _script(monkeypatch, capsys, "online/online_table.py",
                  str(ROOT / "docs/results/online/metrics.json"))
    assert "| o_unrelated | ML-DDPG online minus DDPG online | 5 | +164.7 [+92.2, +237.1] | " \
           "+0.119 [+0.051, +0.195] |" in out.splitlines()


def test_octopus_claims_on_a_fixture_run(tmp_path, monkeypatch, capsys):
    run = _write_run(tmp_path / "runs", "octopus", "unrelated", 90000, "ddpg",
                     {s: _curve(np.full(4, -100.0), terminated_share=t) for s, t in OCTO_TOUCH.items()})
    (tmp_path / "eval" / "e").mkdir(parents=True)
    (tmp_path / "eval" / "e" / "eval.json").write_text(json.dumps(OCTO_EVAL | {"run": str(run)}))
    out = _script(monkeypatch, capsys, "fidelity/octopus_claims.py", "--runs", str(tmp_path / "runs"),
                  "--evals", str(tmp_path / "eval")).splitlines()
    # 16 -+ 4.968 actions; after the excitation 12 and 20 (two values); first touches 300, 200
    assert "| octopus-unrelated-90000-ddpg | 3 | 3 | 16 [11, 21] | 2 | 12, 20 | 300, 200 (2 touched) |" \
        in out, out
    assert "| octopus-unrelated-90000-ddpg | 2 | never | 0.0 | 18 actions | 20 actions | 0.20 | 6.0 |" in out


def test_fqe_table_on_a_fixture_fqe_result(tmp_path, monkeypatch, capsys):
    run = _write_run(tmp_path / "runs", "arm2", "unrelated", 30000, "ddpg", {0: _curve(RAMP)})
    doc = json.loads((ROOT / "docs/results/fqe/arm2-unrelated-ddpg.fqe.json").read_text())
    doc["run"] = str(run)
    doc["policies"] = doc["policies"][:1] + [doc["policies"][-1] | {"value_mean": -3.25, "truth_mean": -4.0}]
    (tmp_path / "fqe" / "a").mkdir(parents=True)
    (tmp_path / "fqe" / "a" / "fqe.json").write_text(json.dumps(doc))
    _script(monkeypatch, capsys, "fqe/fqe_table.py", str(tmp_path / "fqe"), str(tmp_path / "out"))
    lines = (tmp_path / "out" / "summary.md").read_text().splitlines()
    name = doc["policies"][-1]["name"]
    assert f"| {name} | -3.25 | -4.00 | 0.75 |" in lines          # -3.25 - (-4.00)
    assert (tmp_path / "out" / "arm2-unrelated-30000-ddpg.fqe.json").is_file()


def test_fidelity_table_on_three_fixture_erds(tmp_path, monkeypatch, capsys, params_file):
    plant = to_dict(plant_config(Params(), "arm2"))     # 20 s at 50 Hz: 1000 control steps
    # per ERD and seed: DDPG ends at -300 everywhere; ML-DDPG at -300 + d, d per ERD below
    for name, ds in (("erd-s0", (10, 20, 30)), ("erd-s1", (40, 50, 60)), ("erd-s2", (20, 20, 20))):
        runs = tmp_path / "fid" / name / "data" / "runs"
        _write_run(runs, "arm2", "unrelated", 15000, "ddpg", {s: _curve(RAMP * 150) for s in range(3)}, plant)
        _write_run(runs, "arm2", "unrelated", 15000, "mlddpg",
                   {s: _curve(RAMP * 150 + d) for s, d in enumerate(ds)}, plant)
    out = _script(monkeypatch, capsys, "fidelity/fidelity_table.py", "--fidelity", str(tmp_path / "fid"),
                  "--params", str(params_file)).splitlines()
    # per-ERD mean differences 20, 50, 20: their mean 30, s = sqrt((100 + 400 + 100) / 2) =
    # 17.3205, the t-interval over the ERD means 30 -+ 2.484138 * 17.3205 = 30 -+ 43.03
    row = next(line for line in out if line.startswith("| arm2 o_unrelated 15K | 3 x 3 | +30.0 ["))
    assert row.endswith("/ +30.0 [-13.0, +73.0] | +20.0, +50.0, +20.0 |"), row
    lo, hi = (float(v) for v in row.split(" [")[1].split("]")[0].split(", "))
    assert 10.0 <= lo < 30.0 < hi <= 60.0      # the bootstrap's means lie among the differences
    assert (tmp_path / "fid" / "summary.md").is_file()


def test_penalty_support_on_a_short_fixture_run(arm_erd_file, tmp_path, monkeypatch, capsys, params_file):
    from typer.testing import CliRunner

    from mlddpg.cli import app

    run = tmp_path / "run"
    r = CliRunner().invoke(app, ["train", "--algo", "ddpg", "--obs", "unrelated",
                                 "--data", str(arm_erd_file), "--size", "2000", "--seeds", "0-1",
                                 "--steps", "100", "--eval-interval", "50", "--out", str(run),
                                 "--params", str(params_file)])
    assert r.exit_code == 0, r.output
    for every, n in ((30, 67), (1000, 2)):      # the 2,000-observation prefix: ceil(2000 / every)
        out = _script(monkeypatch, capsys, "fidelity/penalty_support.py", str(arm_erd_file), str(run),
                      "--every", str(every)).splitlines()
        cells = out[2].split(" | ")
        assert cells[:3] == [f"| {run}", str(n), "0.000"], out   # 100 learning steps: none beyond +-5
        assert 0.0 < float(cells[3].rstrip(" |")) < 5.0


def _dec_run(root: Path, erd: int, size: int, algo: str, offsets, fixed: bool = False) -> None:
    """A decisive-comparison run: ERD ``erd``'s o_unrelated prefix, RAMP x 150 (final -300) plus
    each seed's offset; ``fixed``: DDPG with the fixed input standardisation."""
    plant = to_dict(plant_config(Params(), "arm2"))
    d = _write_run(root, "arm2", "unrelated", size, algo,
                   {s: _curve(RAMP * 150 + o) for s, o in enumerate(offsets)}, plant)
    spec = json.loads((d / "run.json").read_text())
    spec |= {"data": f"data/erd/arm2-s{erd}.npz",
             "network": {"bn_placement": "fixed"} if fixed else {}}
    (d / "run.json").write_text(json.dumps(spec))


def test_normalisation_table_holm_over_eight_settings(tmp_path, monkeypatch, capsys, params_file):
    fid = tmp_path / "fid"
    # ML-DDPG minus (a) per seed: ERD 0 15K 10, 20, 30; ERD 1 30K 40, 50, 60; ERD 2 30K 20 x 3
    for name, erd, size, ml in (("dec-erd0-unrelated", 0, 15000, (10, 20, 30)),
                                ("dec-erd1", 1, 30000, (40, 50, 60)), ("dec-erd2", 2, 30000, (20,) * 3)):
        _dec_run(fid / name / "data" / "runs", erd, size, "ddpg", (0, 0, 0))
        _dec_run(fid / name / "data" / "runs", erd, size, "mlddpg", ml)
    _dec_run(fid / "dec-fixed-unrelated" / "data" / "runs", 0, 15000, "ddpg", (0, 10, 50), fixed=True)
    # ERD 0 30K: ML-DDPG minus (a) 1, -1, 0 (mean 0, p = 1); one why-* change, +5, +10, +15
    _dec_run(fid / "dec-erd0-unrelated" / "data" / "runs", 0, 30000, "ddpg", (0, 0, 0))
    _dec_run(fid / "dec-erd0-unrelated" / "data" / "runs", 0, 30000, "mlddpg", (1, -1, 0))
    _dec_run(fid / "why-bn-affine" / "data" / "runs", 0, 30000, "ddpg", (5, 10, 15))
    out = tmp_path / "out"
    _script(monkeypatch, capsys, "fidelity/normalisation_table.py", "--fidelity", str(fid),
            "--out", str(out), "--params", str(params_file))
    lines = (out / "summary.md").read_text().splitlines()
    # p: 1 - t / sqrt(t^2 + 2) at t = 2 sqrt(3) (0.0742) and 5 sqrt(3) (0.0131); s = 0: p = 0;
    # mean 0: p = 1. Holm over four: 0, 3 x 0.0131 = 0.0392, 2 x 0.0742 = 0.148, 1
    row = next(r for r in lines if r.startswith("| ERD 0 unrelated 15K | 3 | (a) |"))
    assert row.split(" | ")[3:6] == ["+20 [-4.84, +44.8]", "0.0742", "0.148"], row
    assert any(r.startswith("| ERD 1 unrelated 30K | 3 | (a) | +50 [+25.2, +74.8] | 0.0131 | 0.0392 *")
               for r in lines)
    assert any("the paper's DDPG is +0.0 to +50.0 in raw final return, positive after Holm's "
               "correction in 2 of 4 settings; minus DDPG with a fixed input standardisation it is "
               "+0.0 to +0.0, distinguished from 0 after Holm's correction in none of the 1 settings." in r
               for r in lines)
    why = next(r for r in lines if r.startswith("| scale and shift not learned"))
    assert why.endswith("| -290.0 [-302.4, -277.6] | +10 [-2.42, +22.4] | - |"), why
    # (b): 10 - 0, 20 - 10, 30 - 50: mean 0, one family of one setting
    assert any(r.startswith("| ERD 0 unrelated 15K | 3 | (b) | +0 [") and r.endswith("| 2 / 1 |")
               for r in lines)
    doc = json.loads((out / "summary.json").read_text())
    assert doc["cells"]["ERD 0 unrelated 15K"]["ddpg-fixed"]["values"]["raw_final_return"] == \
        pytest.approx([-300.0, -290.0, -250.0])
    # 30K o_unrelated over ERDs 0-2: per-ERD mean differences 0, 50, 20 (15K is not in it)
    assert doc["over_erds"]["a"]["group_means"] == pytest.approx([0.0, 50.0, 20.0])
    assert (out / "curves.png").stat().st_size > 0
