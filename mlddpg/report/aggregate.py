"""The aggregate over settings with rliable's metrics (Agarwal et al. 2021, "Deep RL at the edge
of the statistical precipice"): the interquartile mean of normalised scores and the probability
of improvement, on a rectangular set (the same seeds on every setting, for both algorithms).

A setting is a task of rliable's score matrices (runs x tasks). Scores are normalised by fixed
per-task references, (R - low) / (high - low): ``low`` the do-nothing (zero-action) return on
the evaluation reference, ``high`` the reward's upper bound (params ``report.references``; 0 on
the arm), so 0 is doing nothing and 1 is the bound. The point estimates are rliable's own
functions (``rliable.metrics.aggregate_iqm``, ``probability_of_improvement``). The stratified
bootstrap around them (runs resampled with replacement inside each task; for the probability
of improvement, each algorithm's runs independently, as rliable's
``StratifiedIndependentBootstrap`` does) is drawn here from the report's seeded generator:
rliable's own bootstrap draws its indices from numpy's global random state, which the
project's determinism rule does not use.

rliable is an optional dependency (the ``pipeline`` extra); without it ``aggregate`` returns
None and the report says so in one line.
"""

from __future__ import annotations

import numpy as np

from mlddpg.report.stats import LEVEL

MISSING = ("the rliable aggregate is skipped: rliable is not installed "
           "(pip install 'mlddpg[pipeline]')")


def rliable_metrics():
    """rliable's metrics module, or None where rliable is not installed."""
    try:
        from rliable import metrics
    except ImportError:
        return None
    return metrics


def normalised(scores, low: float, high: float) -> np.ndarray:
    """(R - low) / (high - low): 0 = the do-nothing return, 1 = the reward's upper bound."""
    if high == low:
        raise ValueError("a task's references must differ")
    return (np.asarray(scores, dtype=np.float64) - low) / (high - low)


def _resample(x: np.ndarray, rng: np.random.Generator, reps: int) -> np.ndarray:
    """``reps`` stratified resamples of the runs x tasks matrix ``x``: (reps, runs, tasks),
    each task's runs drawn with replacement from that task's own column."""
    idx = rng.integers(0, x.shape[0], size=(reps, *x.shape))
    return np.take_along_axis(np.broadcast_to(x, idx.shape), idx, axis=1)


def _percentile(values, level: float) -> tuple[float, float]:
    a = (1 - level) / 2
    lo, hi = np.quantile(np.asarray(values, dtype=np.float64), [a, 1 - a])
    return float(lo), float(hi)


def aggregate(x, y, rng: np.random.Generator, reps: int = 2000, level: float = LEVEL,
              names: tuple[str, str] = ("x", "y")) -> dict | None:
    """Normalised score matrices ``x`` and ``y`` (runs x tasks, the same tasks in the same
    columns): each one's IQM with its stratified-bootstrap percentile interval, and the
    probability that ``x`` improves on ``y`` (P(X_m > Y_m), ties 1/2, averaged over tasks)
    with its interval. None without rliable."""
    metrics = rliable_metrics()
    if metrics is None:
        return None
    x, y = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
    if x.ndim != 2 or x.shape[1] != y.shape[1] or min(x.shape) < 1 or y.shape[0] < 1:
        raise ValueError(f"score matrices must be runs x tasks on the same tasks, got {x.shape} "
                         f"and {y.shape}")
    bx, by = _resample(x, rng, reps), _resample(y, rng, reps)
    out: dict = {"tasks": int(x.shape[1]), "runs": [int(x.shape[0]), int(y.shape[0])],
                 "reps": reps, "level": level, "method": "stratified percentile bootstrap",
                 "iqm": {}}
    for name, m, boot in ((names[0], x, bx), (names[1], y, by)):
        lo, hi = _percentile([metrics.aggregate_iqm(b) for b in boot], level)
        out["iqm"][name] = {"value": float(metrics.aggregate_iqm(m)), "ci_low": lo, "ci_high": hi}
    lo, hi = _percentile([metrics.probability_of_improvement(a, b) for a, b in zip(bx, by)], level)
    out["probability_of_improvement"] = {
        "of": names[0], "over": names[1], "ci_low": lo, "ci_high": hi,
        "value": float(metrics.probability_of_improvement(x, y))}
    return out
