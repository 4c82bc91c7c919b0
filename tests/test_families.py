"""Families of comparisons (Holm) and the rliable aggregate, against hand-computed values."""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest

from mlddpg.common.seeding import numpy_rng
from mlddpg.config.params import ReportConfig, ReportFamily, ScoreReference
from mlddpg.report import aggregate as agg
from mlddpg.report import comparisons_section
from mlddpg.report.families import family, holm, select, sign_count, t_test
from mlddpg.report.stats import RunNumbers


def test_holm_on_three_p_values():
    # sorted 0.01, 0.03, 0.04 -> 3 x 0.01, 2 x 0.03, max(0.06, 1 x 0.04): 0.03, 0.06, 0.06
    assert holm([0.01, 0.04, 0.03]) == pytest.approx([0.03, 0.06, 0.06])
    # the step-down never lowers a later p below an earlier one, and caps at 1
    assert holm([0.5, 0.2, 0.001]) == pytest.approx([0.5, 0.4, 0.003])
    assert holm([0.6, 0.9]) == pytest.approx([1.0, 1.0])


def test_t_test_known_answer():
    # [1, 2, 3]: mean 2, s 1, t = 2 sqrt(3); with 2 df P(|T| < t) = t / sqrt(t^2 + 2)
    t = 2 * math.sqrt(3)
    assert t_test([1.0, 2.0, 3.0]) == pytest.approx(1 - t / math.sqrt(t * t + 2), rel=1e-9)
    assert t_test([1.0, -1.0, 1.0, -1.0]) == pytest.approx(1.0)
    assert t_test([2.0, 2.0]) == 0.0 and t_test([5.0]) is None


def test_sign_count_exact():
    # three positive, one negative, a zero left out: 2 (1 + 4) / 16
    assert sign_count([1.0, -2.0, 3.0, 4.0, 0.0]) == {"positive": 3, "negative": 1, "p": 0.625}
    assert sign_count([1.0] * 10)["p"] == pytest.approx(2 / 1024)


def test_family_adjusts_within_itself():
    members = {"a": [1.0, 2.0, 3.0], "b": [0.5, -0.4, 0.1, 0.2], "c": [10.0, 11.0, 12.0, 9.0]}
    fam = family(members)
    p = [t_test(v) for v in members.values()]
    assert [fam["members"][k]["p_holm"] for k in members] == pytest.approx(holm(p))
    assert fam["m"] == 3 and fam["members"]["c"]["rejected"]
    a = fam["members"]["a"]
    # the Bonferroni-width interval is the t-interval at level 1 - 0.05 / 3: wider
    assert a["bonferroni"]["level"] == pytest.approx(1 - 0.05 / 3)
    assert a["bonferroni"]["ci_low"] < a["ci_low"] and a["bonferroni"]["ci_high"] > a["ci_high"]


def test_select_by_glob():
    names = ["arm2/unrelated/15000", "arm2/redundant/15000", "arm2/unrelated/30000"]
    assert select(names, ["arm2/unrelated/*"]) == [names[0], names[2]]
    assert select(names, ["*/15000", "arm2/unrelated/30000"]) == names


X = np.array([[0.1, 0.5, 0.9], [0.3, 0.7, 0.2]])
Y = np.array([[0.2, 0.5, 0.4], [0.0, 0.6, 0.1]])


def test_aggregate_2x3_known_answer():
    pytest.importorskip("rliable")
    out = agg.aggregate(X, Y, numpy_rng(0, "t"), reps=500, names=("mlddpg", "ddpg"))
    # IQM of six values: the middle four (0.2, 0.3, 0.5, 0.7) and (0.1, 0.2, 0.4, 0.5)
    assert out["iqm"]["mlddpg"]["value"] == pytest.approx(0.425)
    assert out["iqm"]["ddpg"]["value"] == pytest.approx(0.3)
    # P(X > Y) per task, ties 1/2: 3/4, (0.5 + 2) / 4, 3/4
    poi = out["probability_of_improvement"]
    assert poi["value"] == pytest.approx((0.75 + 0.625 + 0.75) / 3)
    assert poi["ci_low"] <= poi["value"] <= poi["ci_high"]
    again = agg.aggregate(X, Y, numpy_rng(0, "t"), reps=500, names=("mlddpg", "ddpg"))
    assert again == out  # the bootstrap draws from the given generator only


def test_stratified_resample_stays_in_its_column():
    boot = agg._resample(X, numpy_rng(1, "t"), 50)
    assert boot.shape == (50, 2, 3)
    for j in range(3):
        assert set(np.unique(boot[:, :, j])) <= set(X[:, j])


def test_without_rliable_the_report_says_so(monkeypatch):
    monkeypatch.setitem(sys.modules, "rliable", None)
    assert agg.aggregate(X, Y, numpy_rng(0, "t")) is None
    table = _table()
    line = comparisons_section.aggregate(table, {"arm2": (-500.0, 1)}, ReportConfig())
    assert line == agg.MISSING


def _table() -> dict:
    """Two settings of two algorithms, seeds 0-2 (the second setting's DDPG also has seed 3)."""
    def numbers(raw, seeds):
        return RunNumbers.from_json({"seeds": seeds, "per_seed": {"raw_final_return": raw}})
    return {
        ("arm2", "unrelated", 15000): {
            "algos": {"ddpg": numbers([-300.0, -250.0, -400.0], [0, 1, 2]),
                      "mlddpg": numbers([-200.0, -240.0, -100.0], [0, 1, 2])},
            "paired": {"raw_final_return": {"values": [100.0, 10.0, 300.0]}}},
        ("arm2", "redundant", 15000): {
            "algos": {"ddpg": numbers([-300.0, -350.0, -200.0, -1.0], [0, 1, 2, 3]),
                      "mlddpg": numbers([-310.0, -300.0, -250.0], [0, 1, 2])},
            "paired": {"raw_final_return": {"values": [-10.0, 50.0, -50.0]}}}}


def test_report_families_and_rectangular_scores():
    pytest.importorskip("rliable")
    cfg = ReportConfig(families=(ReportFamily("unrelated", ("arm2/unrelated/*",)),
                                 ReportFamily("all", ("*",))),
                       references=(ScoreReference("arm2", 0.0),), aggregate_samples=200)
    fams = comparisons_section.families(_table(), cfg)
    assert list(fams["unrelated"]["members"]) == ["arm2/unrelated/15000"]
    assert fams["unrelated"]["members"]["arm2/unrelated/15000"]["p_holm"] == pytest.approx(
        t_test([100.0, 10.0, 300.0]))
    assert fams["all"]["m"] == 2
    tasks, seeds, mats = comparisons_section.scores(_table(), {"arm2": (-500.0, 1)}, cfg)
    assert seeds == [0, 1, 2]          # seed 3 ran for one algorithm only: left out
    # (R - (-500)) / (0 - (-500)): DDPG's -300 -> 0.4
    assert mats["ddpg"][:, 0] == pytest.approx([0.4, 0.5, 0.2])
    lines = comparisons_section.section(fams, comparisons_section.aggregate(
        _table(), {"arm2": (-500.0, 1)}, cfg))
    assert any(line.startswith("| arm2/unrelated/15000 | 3 |") for line in lines)
    assert any("probability that ML-DDPG improves on DDPG" in line for line in lines)


def test_fqe_regret_at_1_within_each_seed_over_seeds():
    from mlddpg.report.fqe_section import regret_over_seeds

    def pol(*cells):  # (value, truth) per seed
        return {"seeds": [{"value": v, "truth": t} for v, t in cells]}
    # seed 0: FQE picks policy 1 (value -1), truth -5; best truth -2 -> regret 3
    # seed 1: FQE picks policy 2 (value 0), truth -1, the best -> regret 0
    # seed 2: FQE picks policy 0 (value 9), truth -4; best -3 -> regret 1
    doc = {"seeds": [0, 1, 2], "policies": [pol((-3, -2), (-5, -3), (9, -4)),
                                            pol((-1, -5), (-2, -6), (1, -3)),
                                            pol((-2, -4), (0, -1), (0, -9))]}
    r = regret_over_seeds(doc)
    assert r["values"] == [3.0, 0.0, 1.0] and r["n"] == 3 and r["method"] == "t-interval"
    assert r["mean"] == pytest.approx(4 / 3)
    doc["policies"][0]["seeds"][0]["truth"] = None  # no plant: no truth, no regret
    assert regret_over_seeds(doc) is None
