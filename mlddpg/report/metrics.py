"""Learning-curve metrics of the paper's appendix (the paper's Appendix), pure numpy.

R_j is the evaluation return after j * T learning steps (j = 1..N), averaged over runs.
- normalise so that min_j R_j = -1 (divide by |min_j R_j|);
- final performance R_f: mean of the normalised R_j over the last c learning steps;
- settling time tau_s = T * (last j with |R_f - R_j| >= eps |R_f|), 0 if there is none;
- [ours] robust settling time: the same with the band widened to the curve's own jitter,
  max(eps |R_f|, 2 s_f), s_f the standard deviation of the normalised R_j over the final
  window (a flat but noisy curve then settles where it flattens, not at its last wobble);
- tau_p = T * (first j with (R_j - R_1) / (R_f - R_1) >= p / 100); rise time tau_90 - tau_10.
A curve that never moves (R_f = R_1) has risen from the start: rise time 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class CurveMetrics:
    rise_time: float       # learning steps
    settling_time: float   # learning steps
    final_return: float    # normalised R_f
    settling_time_robust: float = float("nan")  # learning steps, the band at least 2 s_f

    def __getitem__(self, key: str) -> float:
        return getattr(self, key)

    def as_dict(self) -> dict[str, float]:
        return {"rise_time": self.rise_time, "settling_time": self.settling_time,
                "final_return": self.final_return,
                "settling_time_robust": self.settling_time_robust}


def normalise(returns: np.ndarray) -> np.ndarray:
    """Divide by |min| so that the minimum is -1 (left as is when the minimum is 0)."""
    r = np.asarray(returns, dtype=np.float64)
    scale = abs(r.min())
    return r / scale if scale > 0 else r.copy()


def _first_reaching(ratio: np.ndarray, level: float) -> int:
    hits = np.flatnonzero(ratio >= level - 1e-12)
    return int(hits[0]) + 1 if len(hits) else len(ratio)


def final_window(c: int, eval_interval: int) -> int:
    """How many evaluations the final c learning steps span."""
    return max(1, int(round(c / eval_interval)))


def _settling(rn: np.ndarray, r_f: float, tol: float, eval_interval: int) -> float:
    """T * (last j with |R_f - R_j| >= tol), 0 if none (tol 0: any deviation counts)."""
    dev = np.abs(r_f - rn)
    off = np.flatnonzero(dev >= tol * (1 - 1e-12) if tol > 0 else dev > 0)
    return float(eval_interval * (off[-1] + 1)) if len(off) else 0.0


def curve_metrics(returns, eval_interval: int = 100, c: int = 1000,
                  eps: float = 0.05) -> CurveMetrics:
    """Rise time, settling times (the paper's and the robust one; learning steps) and the
    normalised final return of a curve.

    ``returns``: [n_evals] or [n_runs, n_evals]; entry j is the evaluation after
    (j + 1) * eval_interval learning steps. Runs are averaged first.
    """
    r = np.asarray(returns, dtype=np.float64)
    if r.ndim == 2:
        r = r.mean(axis=0)
    if r.ndim != 1 or len(r) == 0 or not np.isfinite(r).all():
        raise ValueError("returns must be a non-empty finite [n_evals] or [n_runs, n_evals] array")
    n_final = final_window(c, eval_interval)
    if n_final > len(r):
        raise ValueError(f"the curve has {len(r)} evaluations, fewer than the {n_final} that "
                         f"c = {c} steps span")
    rn = normalise(r)
    r_f = float(rn[-n_final:].mean())
    settling = _settling(rn, r_f, eps * abs(r_f), eval_interval)
    jitter = float(rn[-n_final:].std(ddof=1)) if n_final > 1 else 0.0
    robust = _settling(rn, r_f, max(eps * abs(r_f), 2.0 * jitter), eval_interval)
    span = r_f - rn[0]
    if span == 0:
        rise = 0.0
    else:
        ratio = (rn - rn[0]) / span
        rise = float(eval_interval * (_first_reaching(ratio, 0.9) - _first_reaching(ratio, 0.1)))
    return CurveMetrics(rise, settling, r_f, robust)


def first_reach(curves: np.ndarray, level: float, eval_interval: int, window: int = 1000
                ) -> float | None:
    """The first learning step at which the seed-mean curve (curves: (K, T), one evaluation
    every ``eval_interval`` steps), averaged over ``window`` steps, reaches raw return
    ``level``; None if it never does [ours: a speed measure that, unlike tau_rise, does not
    depend on the curve's own final level]."""
    w = max(1, window // eval_interval)
    smooth = np.convolve(np.asarray(curves, dtype=np.float64).mean(0), np.ones(w) / w, mode="valid")
    hit = np.flatnonzero(smooth >= level)
    return None if not len(hit) else float((hit[0] + w) * eval_interval)
