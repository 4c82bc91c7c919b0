import numpy as np
import pytest

from mlddpg.report.metrics import curve_metrics


def test_clean_step():
    # -10 for 10 evaluations, then -2: normalised -1 then -0.2
    m = curve_metrics(np.r_[np.full(10, -10.0), np.full(20, -2.0)])
    assert m.final_return == pytest.approx(-0.2)
    assert m.settling_time == 1000  # the last evaluation off by >= 5% is j = 10
    assert m.rise_time == 0  # tau_10 = tau_90 = 1100


def test_linear_ramp():
    # R_j = -10 + (j - 1) for j = 1..10, then -1: ratio (j - 1) / 9
    r = np.r_[np.arange(-10.0, 0.0), np.full(20, -1.0)]
    m = curve_metrics(r)
    assert m.final_return == pytest.approx(-0.1)
    assert m["rise_time"] == 1000 - 200  # tau_90 at j = 10, tau_10 at j = 2
    assert m.settling_time == 900  # j = 9 is 0.1 off, j = 10 is on


def test_sigmoid():
    j = np.arange(1, 101)
    r = -10 + 9 / (1 + np.exp(-(j - 40) / 4.0))
    m = curve_metrics(r)
    rn = r / abs(r.min())  # the minimum is R_1 = -10 + 9 sigma(-9.75)
    r_f = rn[-10:].mean()
    ratio = (rn - rn[0]) / (r_f - rn[0])
    t10, t90 = np.argmax(ratio >= 0.1) + 1, np.argmax(ratio >= 0.9) + 1
    assert m.rise_time == 100 * (t90 - t10)
    # |R_f - R_j| = 0.9 (1 - sigma) >= 0.05 * 0.1: at j = 60, 0.9 e^-5 / (1 + e^-5) = 0.0060;
    # at j = 61, 0.9 e^-5.25 / (1 + e^-5.25) = 0.0047 -> settled after j = 60
    assert m.settling_time == 6000
    assert m.final_return == pytest.approx(r_f)


def test_dip_after_settling_moves_the_settling_time():
    r = np.r_[np.full(5, -10.0), np.full(25, -2.0)]
    assert curve_metrics(r).settling_time == 500
    r[14] = -5.0  # j = 15 dips to -0.5 after the curve had settled
    m = curve_metrics(r)
    assert m.settling_time == 1500 and m.final_return == pytest.approx(-0.2)


def test_flat_curve():
    m = curve_metrics(np.full(30, -3.0))
    assert (m.rise_time, m.settling_time, m.final_return) == (0.0, 0.0, -1.0)


def test_runs_are_averaged_first():
    a = np.r_[np.full(10, -10.0), np.full(20, -2.0)]
    b = np.r_[np.full(10, -6.0), np.full(20, -4.0)]
    m = curve_metrics(np.stack([a, b]))
    assert m.final_return == pytest.approx(-3 / 8)
    assert m.as_dict() == curve_metrics((a + b) / 2).as_dict()


def test_eval_interval_and_window():
    r = np.r_[np.full(10, -10.0), np.full(20, -2.0)]
    m = curve_metrics(r, eval_interval=50, c=500)
    assert m.settling_time == 500
    with pytest.raises(ValueError):
        curve_metrics(np.full(5, -1.0))  # fewer evaluations than c = 1000 steps span


def test_robust_settling_time_widens_the_band_to_the_final_jitter():
    """A curve that jumps at j = 5 and then alternates -2 +- 0.3 (normalised -0.2 +- 0.03):
    the paper's band eps |R_f| = 0.01 is narrower than the jitter, so tau_s is the last
    evaluation but one; the robust band 2 s_f (s_f = 0.03 * sqrt(10 / 9) over the final 10)
    contains every wobble, so it settles at the jump."""
    r = np.r_[np.full(5, -10.0), -2.0 + 0.3 * (-1.0) ** np.arange(25)]
    m = curve_metrics(r)
    assert m.final_return == pytest.approx(-0.2)
    assert m.settling_time == 3000  # the last evaluation, j = 30, is 0.03 off
    assert m.settling_time_robust == 500
    # a clean curve has no jitter: both agree
    clean = curve_metrics(np.r_[np.full(10, -10.0), np.full(20, -2.0)])
    assert clean.settling_time_robust == clean.settling_time == 1000
    # jitter does not hide a late dip: a dip of 0.3 normalised after settling still counts
    r[19] = -5.0
    assert curve_metrics(r).settling_time_robust == 2000


def test_first_reach_of_a_ramp_by_hand():
    """A seed mean rising linearly from -600 to 0 over 400 evaluations (every 100 steps):
    its 1,000-step average at window start j is -600 + 600 (j + 4.5) / 399, which first
    reaches -300.5 at j = 195, i.e. after (195 + 10) x 100 steps."""
    from mlddpg.report.metrics import first_reach
    ramp = -600 + 600 * np.arange(400) / 399
    curves = np.stack((ramp - 50, ramp + 50))   # two seeds around it
    assert first_reach(curves, -300.5, 100) == 20500.0   # a hair below the tie at j = 195
    assert first_reach(curves, 1.0, 100) is None
    assert first_reach(np.zeros((3, 50)), -1.0, 100) == 1000.0   # reached in the first window
