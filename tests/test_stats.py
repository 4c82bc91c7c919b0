"""The report's statistics: Student t in closed form, the t-interval's and the percentile
bootstrap's coverage at the seed counts the report meets, the small-n rule, the paper's headline
percentages, and the R_f sign check."""

import json
from pathlib import Path

import numpy as np
import pytest

from mlddpg.config.params import ReportConfig
from mlddpg.report import stats
from mlddpg.report.paper_numbers import PAPER_TABLE2, headline


@pytest.mark.parametrize("df, t975", [(1, 12.7062047), (2, 4.30265273), (4, 2.77644511),
                                      (9, 2.26215716), (29, 2.04522964)])
def test_t_quantile_matches_the_tables(df, t975):
    assert stats.t_quantile(0.95, df) == pytest.approx(t975, rel=1e-7)


def _coverage(n: int, trials: int, boot: bool) -> float:
    """Share of ``trials`` normal samples of size n whose 95% interval holds the true mean 0."""
    rng = np.random.default_rng(n)
    x = rng.standard_normal((trials, n))
    if not boot:
        half = stats.t_quantile(0.95, n - 1) * x.std(axis=1, ddof=1) / np.sqrt(n)
        return float((np.abs(x.mean(axis=1)) < half).mean())
    idx = rng.integers(0, n, size=(trials, 2000, n))
    means = np.take_along_axis(x[:, None, :].repeat(2000, 1), idx, 2).mean(axis=2)
    lo, hi = np.quantile(means, [0.025, 0.975], axis=1)
    return float(((lo < 0) & (0 < hi)).mean())


@pytest.mark.parametrize("n", [3, 5])
def test_t_interval_covers_95_percent_and_the_percentile_bootstrap_does_not(n):
    """The coverage docs/method.md states: the t-interval 95% at every n; the percentile
    bootstrap about 85% at n = 5 and about 75% at n = 3."""
    assert _coverage(n, 40_000, boot=False) == pytest.approx(0.95, abs=0.005)
    assert _coverage(n, 2_000, boot=True) == pytest.approx({3: 0.75, 5: 0.85}[n], abs=0.03)


def test_interval_small_n_shows_values_and_the_t_interval_from_three():
    one = stats.interval([2.0])
    assert one["ci_low"] is None and one["values"] == [2.0] and one["method"] == stats.VALUES
    assert stats.interval_cell(stats.interval([1.0, 3.0])) == "+1, +3"
    m = stats.interval([1.0, 2.0, 6.0], np.random.default_rng(0), 2000)
    half = 4.30265273 * np.std([1, 2, 6], ddof=1) / np.sqrt(3)
    assert m["n"] == 3 and m["method"] == "t-interval" and m["mean"] == pytest.approx(3.0)
    assert (m["ci_low"], m["ci_high"]) == pytest.approx((3 - half, 3 + half))
    # the percentile bootstrap kept beside it is the narrower one
    assert m["ci_low"] < m["bootstrap"]["ci_low"] < m["bootstrap"]["ci_high"] < m["ci_high"]
    assert stats.method_cell(m) == "3, t-interval"
    assert stats.spread_cell([1.0, 3.0]) == "2.0 +- 1.4" and stats.sample_std([5.0]) is None


def test_the_papers_headline_percentages_from_its_own_table():
    """The ratios of Table II's means over the three ERD sizes (docs/method.md): the paper's
    rounded table gives +38.3 / -28.7 / -36.1 and +8.2 / +28.0 / +39.3 against the stated
    +37.8 / -29 / -36.2 and +8.1 / +28.7 / +39."""
    expect = {"unrelated": (38.3, -28.7, -36.1), "redundant": (8.2, 28.0, 39.3)}
    for obs, (f, r, s) in expect.items():
        cells = {(size, a): PAPER_TABLE2[("arm2", obs, size)][a]
                 for size in (15000, 30000, 90000) for a in ("ddpg", "mlddpg")}
        h = headline(cells)
        assert (h["final_performance"], h["rise"], h["settling"]) == pytest.approx((f, r, s), abs=0.06)


def test_paired_flags_a_sign_flip_between_per_seed_and_seed_averaged_r_f():
    """Per seed ML-DDPG is behind (-0.05 on average) while the seed-averaged curves' R_f says
    ahead (+0.02): the report must say so."""
    def numbers(finals, r_f):
        return stats.RunNumbers.from_json({"seeds": [0, 1, 2], "final_return": r_f,
                                           "per_seed": {"raw_final_return": [0.0] * 3,
                                                        "final_return": finals,
                                                        "final_distance": [0.0] * 3}})
    cfg = ReportConfig(bootstrap_samples=200)
    p = stats.paired({"ddpg": numbers([-0.10, -0.20, -0.30], -0.17),
                      "mlddpg": numbers([-0.15, -0.25, -0.35], -0.15)}, cfg, ("arm2", "x", 1))
    assert p["final_return"]["mean"] == pytest.approx(-0.05)
    assert p["final_return"]["of_seed_averaged_curves"] == pytest.approx(0.02)
    assert p["final_return"]["sign_differs"] and p["n_pairs"] == 3


def test_headline_has_no_percentage_where_a_mean_is_zero():
    cells = {(s, a): (0.0, 1.0, -0.2) for s in (15000, 30000, 90000) for a in ("ddpg", "mlddpg")}
    h = headline(cells)
    assert h["rise"] is None and h["settling"] == pytest.approx(0.0) and h["final_performance"] == 0.0


def test_gain_over_zero_action_reads_the_same_for_either_sign_of_reward():
    """Hopper-like positive rewards: a policy below doing nothing is negative, as on the arm."""
    assert stats.gain_over_zero_action(100.0, 300.0) == pytest.approx(-2 / 3)   # worse than nothing
    assert stats.gain_over_zero_action(600.0, 300.0) == pytest.approx(1.0)      # twice nothing
    assert stats.gain_over_zero_action(-150.0, -600.0) == pytest.approx(0.75)   # arm: 1 = perfect
    assert stats.gain_over_zero_action(-900.0, -600.0) == pytest.approx(-0.5)
    assert stats.gain_over_zero_action(5.0, 0.0) is None


def test_hierarchical_bootstrap_resamples_groups_then_seeds():
    """Two levels: with every seed equal inside its group only the groups vary, so the interval
    lies between the smallest and largest group mean and matches a bootstrap of the group
    means; with equal groups only the seeds vary; identical values give a zero-width interval."""
    from mlddpg.report.stats import hierarchical_bootstrap, paired_bootstrap
    rng = np.random.default_rng(0)
    groups = [np.full(5, 1.0), np.full(5, 2.0), np.full(5, 6.0)]
    h = hierarchical_bootstrap(groups, rng)
    assert h["mean"] == 3.0 and h["n"] == 15 and h["groups"] == 3
    assert 1.0 <= h["ci_low"] < 3.0 < h["ci_high"] <= 6.0
    _, lo, hi = paired_bootstrap(np.array([1.0, 2.0, 6.0]), np.random.default_rng(1))
    assert abs(h["ci_low"] - lo) < 0.2 and abs(h["ci_high"] - hi) < 0.2
    # the t-interval over the three group means, df 2: 3 +- 4.303 * s / sqrt(3)
    s = np.std([1.0, 2.0, 6.0], ddof=1)
    assert h["over_groups"]["ci_high"] == pytest.approx(3.0 + 4.3027 * s / np.sqrt(3), rel=1e-4)
    same = [np.array([0.0, 1.0, 2.0, 3.0, 4.0])] * 3
    w = hierarchical_bootstrap(same, np.random.default_rng(2))
    assert w["mean"] == 2.0 and 0.5 < w["ci_low"] < 2.0 < w["ci_high"] < 3.5
    flat = hierarchical_bootstrap([np.full(4, 7.0)] * 3, np.random.default_rng(3))
    assert flat["ci_low"] == flat["ci_high"] == 7.0
    with pytest.raises(ValueError):
        hierarchical_bootstrap([np.ones(3)], rng)


def test_the_gain_ratio_is_withheld_where_r_zero_is_near_0():
    from mlddpg.runs.curve import CURVE_COLUMNS
    from mlddpg.runs.folders import RunData

    def run(finals):
        n = 20
        curve = {c: np.zeros((len(finals), n)) for c in CURVE_COLUMNS}
        curve["return"] = np.array([[-500.0] * 5 + [f] * 15 for f in finals])
        curve["discounted_return"] = np.ones((len(finals), n))
        spec = {"env": "x", "algo": "ddpg", "obs_type": "unrelated", "size": 1,
                "seeds": list(range(len(finals))), "data": "d.npz"}
        return RunData(Path("/r"), spec, np.arange(1, n + 1) * 100, curve)
    # HalfCheetah-like: R_zero -0.8, final returns 300 and 500 (std 141): the ratio is withheld
    n = stats.run_numbers(run([300.0, 500.0]), -0.8, ReportConfig())
    assert n.over_zero_action == pytest.approx(400.8) and n.gain_over_zero_action is None
    # the arm: R_zero -585 against a spread of 14: the ratio stays, (R - R_zero) / |R_zero|
    n = stats.run_numbers(run([-150.0, -170.0]), -585.0, ReportConfig())
    assert n.gain_over_zero_action == pytest.approx(425 / 585)
    # metrics.json's entry is the record's writer and reader: it reads back to the same record
    assert stats.RunNumbers.from_json(json.loads(json.dumps(n.as_json()))) == n
    assert list(n.as_json())[:3] == ["n_seeds", "seeds", "rise_time"] and "data_per_seed" not in n.as_json()
