"""The report's numbers per run and the paired ML-DDPG minus DDPG comparison with bootstrap
intervals (the paper's metrics of its Appendix via ``report.metrics``; the rest is ours)."""

from __future__ import annotations

import numpy as np

from mlddpg.common.errors import DataError
from mlddpg.common.seeding import numpy_rng
from mlddpg.config.algorithms import PAIRED
from mlddpg.config.params import ReportConfig
from mlddpg.report.metrics import curve_metrics, final_window
from mlddpg.runs.folders import RunData


def number_cell(v: float | None, digits: int = 2) -> str:
    """A table cell: the value, or "-" where there is none (None, NaN)."""
    return "-" if v is None or not np.isfinite(v) else f"{v:.{digits}f}"


def interval_cell(m: dict | None) -> str:
    """A table cell of ``paired``'s {mean, ci_low, ci_high}: "+m [+lo, +hi]", or "-"."""
    if not m or not np.isfinite(m["mean"]):
        return "-"
    return f"{m['mean']:+.3g} [{m['ci_low']:+.3g}, {m['ci_high']:+.3g}]"


def mean_interval(values, rng: np.random.Generator, samples: int = 10000) -> tuple[float, float, float]:
    """Mean over seeds and its 95% percentile bootstrap interval."""
    return paired_bootstrap(np.asarray(values, dtype=np.float64), rng, samples)


def paired_bootstrap(diff: np.ndarray, rng: np.random.Generator, samples: int = 10000,
                     level: float = 0.95) -> tuple[float, float, float]:
    """Mean of per-seed differences and its percentile bootstrap interval (resampling seeds)."""
    d = np.asarray(diff, dtype=np.float64)
    means = d[rng.integers(0, len(d), size=(samples, len(d)))].mean(axis=1)
    a = (1 - level) / 2
    lo, hi = np.quantile(means, [a, 1 - a])
    return float(d.mean()), float(lo), float(hi)


def run_numbers(run: RunData, zero_return: float, cfg: ReportConfig) -> dict:
    """Table II cells of one setting x algorithm plus the per-seed finals they rest on.

    Paper metrics (the paper's Appendix) on the seed-averaged curve; beside them the raw final
    return, final tip distance, the return normalised by the zero-action return (-1 = as bad as
    doing nothing, 0 = perfect), the shares of actions beyond the saturation bound and beyond
    the actuator's limits, the share of evaluation episodes that ended on the task's terms
    (the octopus's touch; over the window and at the last evaluation), and overestimation
    (mean Q minus realised discounted return) over the same final window.
    """
    ret, n_final = run.curve["return"], final_window(cfg.final_steps, run.eval_interval)
    try:
        m = curve_metrics(ret, run.eval_interval, cfg.final_steps, cfg.settle_eps)
        per_seed = [curve_metrics(r, run.eval_interval, cfg.final_steps, cfg.settle_eps) for r in ret]
    except ValueError as exc:
        raise DataError(f"{run.path}: {exc} (report.final_steps = {cfg.final_steps})") from None
    final = lambda col: run.curve[col][:, -n_final:].mean(axis=1)  # noqa: E731
    raw = final("return")
    over = final("mean_q") - final("discounted_return")
    return {
        "n_seeds": len(run.seeds), "seeds": run.seeds,
        "rise_time": m.rise_time, "settling_time": m.settling_time, "final_return": m.final_return,
        "settling_time_robust": m.settling_time_robust,
        "raw_final_return": float(raw.mean()), "raw_final_return_std": float(raw.std()),
        "zero_normalised_return": float(raw.mean() / abs(zero_return)),
        "final_distance": float(final("final_distance").mean()),
        "saturation_share": float(final("saturation_share").mean()),
        "limit_share": float(final("limit_share").mean()),
        "terminated_share": float(final("terminated_share").mean()),
        "final_terminated_share": float(run.curve["terminated_share"][:, -1].mean()),
        "overestimation": float(over.mean()),
        "per_seed": {"raw_final_return": raw.tolist(),
                     "final_return": [p.final_return for p in per_seed],
                     "final_distance": final("final_distance").tolist()},
    }


def paired(numbers: dict, cfg: ReportConfig, key: tuple, pair: tuple[str, str] = PAIRED) -> dict | None:
    """``pair[1]`` minus ``pair[0]`` (default ML-DDPG minus DDPG) on the same ERD, seed by seed
    (seeds both ran)."""
    if not all(a in numbers for a in pair):
        return None
    d, m = numbers[pair[0]], numbers[pair[1]]
    common = [s for s in m["seeds"] if s in d["seeds"]]
    if not common:
        return None
    out: dict = {"n_pairs": len(common)}
    for i, name in enumerate(("raw_final_return", "final_return", "final_distance")):
        diff = np.array([m["per_seed"][name][m["seeds"].index(s)] - d["per_seed"][name][d["seeds"].index(s)]
                         for s in common])
        tag = "" if pair == PAIRED else f"/{pair[1]}-{pair[0]}"
        rng = numpy_rng(cfg.seed, f"bootstrap/{'/'.join(map(str, key))}/{i}{tag}")
        mean, lo, hi = paired_bootstrap(diff, rng, cfg.bootstrap_samples)
        out[name] = {"mean": mean, "ci_low": lo, "ci_high": hi}
    return out
