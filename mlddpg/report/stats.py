"""The report's numbers per run, the paired ML-DDPG minus DDPG comparison and the intervals of
both (the paper's metrics of its Appendix via ``report.metrics``; the rest is ours).

Every interval is a 95% t-interval on per-seed values or per-seed paired differences
(``interval``), printed with n and its method; below n = 3 the report shows the values
instead. The percentile bootstrap of earlier reports is kept beside it in metrics.json only:
at n = 5 it covers about 85% and at n = 3 about 75% (docs/method.md#statistics)."""

from __future__ import annotations

from dataclasses import dataclass, field, fields

import numpy as np

from mlddpg.common.errors import DataError
from mlddpg.common.schema import OMIT_DEFAULT, to_dict
from mlddpg.common.seeding import numpy_rng
from mlddpg.config.algorithms import PAIRED
from mlddpg.config.params import ReportConfig
from mlddpg.report.metrics import curve_metrics, final_window
from mlddpg.runs.folders import RunData

MIN_N = 3                      # below it the report shows the values, not an interval
LEVEL = 0.95
T_INTERVAL = "t-interval"
PERCENTILE = "percentile bootstrap"
VALUES = "values (n < 3)"
# Coverage of a nominal 95% interval for the mean of n normal values (docs/method.md#statistics;
# tests/test_stats.py checks them by simulation): the t-interval's is 95% at every n; the
# percentile bootstrap's is that of mean +- 1.96 s sqrt((n - 1) / n) / sqrt(n), i.e. 2 P(T_{n-1} <
# 1.96 sqrt((n - 1) / n)) - 1, before the bootstrap's own discreteness.


def number_cell(v: float | None, digits: int = 2) -> str:
    """A table cell: the value, or "-" where there is none (None, NaN)."""
    return "-" if v is None or not np.isfinite(v) else f"{v:.{digits}f}"


def interval_cell(m: dict | None, scale: float = 1.0, digits: int | None = None,
                  signed: bool | None = None) -> str:
    """A table cell of ``interval``'s dict: "+m [+lo, +hi]", the values themselves below
    n = 3 ("+a, +b"), or "-"; ``scale`` divides every number (1000: thousands of steps);
    ``digits`` fixed decimals (default 3 significant digits); ``signed`` a leading "+"
    (default: with significant digits, a difference)."""
    if not m or m.get("mean") is None or not np.isfinite(m["mean"]):
        return "-"
    sign = "+" if (digits is None if signed is None else signed) else ""
    spec = f"{sign}.3g" if digits is None else f"{sign}.{digits}f"
    f = lambda v: format(v / scale, spec)  # noqa: E731
    if m.get("ci_low") is None:
        return ", ".join(f(v) for v in m.get("values", [m["mean"]]))
    return f"{f(m['mean'])} [{f(m['ci_low'])}, {f(m['ci_high'])}]"


def method_cell(m: dict | None) -> str:
    """n and the interval's method beside an interval cell: "5, t-interval"."""
    return "-" if not m else f"{m['n']}, {m['method']}"


def mean_std_cell(mean: float, std: float | None, digits: int = 1) -> str:
    """"mean +- std", the mean alone where there is no std (one seed)."""
    return f"{mean:.{digits}f}" if std is None else f"{mean:.{digits}f} +- {std:.{digits}f}"


def spread_cell(values, digits: int = 1) -> str:
    """Mean +- sample standard deviation (ddof 1) of per-seed values; the mean alone for one."""
    return mean_std_cell(float(np.mean(values)), sample_std(values), digits)


def sample_std(values) -> float | None:
    """Sample standard deviation (ddof 1); None for fewer than two values."""
    x = np.asarray(values, dtype=np.float64)
    return float(x.std(ddof=1)) if len(x) > 1 else None


def t_coverage(t: float, df: int) -> float:
    """P(|T| < t) for Student's t with integer ``df`` degrees of freedom, in closed form
    (with theta = atan(t / sqrt(df)): odd df, (2/pi)(theta + sin theta sum_k c_k cos^(2k+1)
    theta); even df, sin theta sum_k d_k cos^(2k) theta; Abramowitz & Stegun 26.7.3-4)."""
    if df < 1:
        raise ValueError(f"df must be >= 1, got {df}")
    theta = np.arctan(t / np.sqrt(df))
    c, s = np.cos(theta), np.sin(theta)
    if df % 2:
        term, total = c, 0.0
        for k in range(1, (df - 1) // 2 + 1):
            total += term
            term *= c * c * (2 * k) / (2 * k + 1)
        return float(2 / np.pi * (theta + s * total)) if df > 1 else float(2 / np.pi * theta)
    term, total = 1.0, 0.0
    for k in range(1, df // 2 + 1):
        total += term
        term *= c * c * (2 * k - 1) / (2 * k)
    return float(s * total)


def t_quantile(level: float, df: int) -> float:
    """The t with P(|T| < t) = ``level`` (two-sided), by bisection on ``t_coverage``."""
    lo, hi = 0.0, 1.0
    while t_coverage(hi, df) < level:
        hi *= 2
    for _ in range(200):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if t_coverage(mid, df) < level else (lo, mid)
    return (lo + hi) / 2


def interval(values, rng: np.random.Generator | None = None, samples: int = 10000,
             level: float = LEVEL) -> dict:
    """The mean of per-seed values (or per-seed paired differences) with its two-sided
    ``level`` t-interval, mean +- t_{n-1} s / sqrt(n) (s with ddof 1), from n = 3 on; below
    it the values themselves (``ci_low`` and ``ci_high`` None). With ``rng``, the percentile
    bootstrap beside it (``bootstrap``), for comparison only: it covers less (MIN_N's note)."""
    x = np.asarray(values, dtype=np.float64)
    n = len(x)
    out: dict = {"mean": float(x.mean()) if n else None, "n": n, "values": x.tolist(),
                 "method": T_INTERVAL if n >= MIN_N else VALUES, "ci_low": None, "ci_high": None}
    if n >= MIN_N:
        half = t_quantile(level, n - 1) * float(x.std(ddof=1)) / np.sqrt(n)
        out["ci_low"], out["ci_high"] = out["mean"] - half, out["mean"] + half
        if rng is not None:
            _, lo, hi = paired_bootstrap(x, rng, samples, level)
            out["bootstrap"] = {"method": PERCENTILE, "ci_low": lo, "ci_high": hi}
    return out


def paired_bootstrap(diff: np.ndarray, rng: np.random.Generator, samples: int = 10000,
                     level: float = LEVEL) -> tuple[float, float, float]:
    """Mean of per-seed differences and its percentile bootstrap interval (resampling seeds)."""
    d = np.asarray(diff, dtype=np.float64)
    means = d[rng.integers(0, len(d), size=(samples, len(d)))].mean(axis=1)
    a = (1 - level) / 2
    lo, hi = np.quantile(means, [a, 1 - a])
    return float(d.mean()), float(lo), float(hi)


HIERARCHICAL = "hierarchical bootstrap"


def hierarchical_bootstrap(groups, rng: np.random.Generator, samples: int = 10000,
                           level: float = LEVEL) -> dict:
    """The mean over groups (ERDs) of each group's mean per-seed value, with a two-level
    percentile bootstrap interval: draw the groups with replacement, then inside every drawn
    group its seeds with replacement (Davison and Hinkley 1997, Sec. 3.8; resampling at both
    levels). Beside it a t-interval on the G group means (df G - 1), which covers the
    group-to-group variance at small G; the bootstrap's top level covers less there (MIN_N's
    note: about 75% at G = 3)."""
    gs = [np.asarray(g, dtype=np.float64) for g in groups]
    if len(gs) < 2 or any(len(g) < 1 for g in gs):
        raise ValueError("a hierarchical bootstrap needs at least two non-empty groups")
    n_groups = len(gs)
    pick = rng.integers(0, n_groups, size=(samples, n_groups))
    # inner[s, i, j]: sample s's seeds of group j drawn afresh for position i (a group drawn
    # twice into one sample gets two independent draws of its seeds)
    inner = np.empty((samples, n_groups, n_groups))
    for i in range(n_groups):
        for j, g in enumerate(gs):
            inner[:, i, j] = g[rng.integers(0, len(g), size=(samples, len(g)))].mean(axis=1)
    means = np.take_along_axis(inner, pick[:, :, None], axis=2)[:, :, 0].mean(axis=1)
    a = (1 - level) / 2
    lo, hi = np.quantile(means, [a, 1 - a])
    group_means = [float(g.mean()) for g in gs]
    return {"mean": float(np.mean(group_means)), "n": sum(len(g) for g in gs), "groups": len(gs),
            "method": HIERARCHICAL, "ci_low": float(lo), "ci_high": float(hi),
            "group_means": group_means, "over_groups": interval(group_means)}


def gain_over_zero_action(ret: float, zero: float) -> float | None:
    """(R - R_zero) / |R_zero|: 0 = no better than doing nothing, > 0 better, < 0 worse, for
    any sign of reward (for rewards <= 0 with 0 at the goal, as on the arm, 1 = perfect);
    None where R_zero is 0."""
    return None if zero == 0 else (ret - zero) / abs(zero)


def gain_is_meaningful(zero: float, spread: float | None, difference: float) -> bool:
    """Whether ``gain_over_zero_action``'s ratio says anything: |R_zero| at least the returns'
    spread over seeds (their sample std; for one seed, a tenth of |R - R_zero|). Where R_zero
    is near 0 against the returns (HalfCheetah's -0.8) the ratio explodes and only the raw
    difference R - R_zero is shown."""
    scale = spread if spread is not None else 0.1 * abs(difference)
    return abs(zero) > 0 and abs(zero) >= scale


PER_SEED = ("rise_time", "settling_time", "settling_time_robust", "final_return")


@dataclass(frozen=True)
class RunNumbers:
    """One run's numbers in the report (``run_numbers``): its writer (``as_json``, metrics.json's
    entry, in this field order) and its reader (``from_json``) in one record. Times in learning
    steps; the ``seed_*`` entries are ``interval``s of the per-seed values; ``per_seed`` holds
    the raw final return, R_f and the tip distance of every seed, which the paired comparison
    pairs; ``protocol`` what two runs must share to be paired."""

    n_seeds: int
    seeds: list
    rise_time: float
    settling_time: float
    final_return: float
    settling_time_robust: float
    seed_rise_time: dict
    seed_settling_time: dict
    seed_settling_time_robust: dict
    seed_final_return: dict
    raw_final_return: float
    raw_final_return_std: float | None
    over_zero_action: float
    gain_over_zero_action: float | None
    final_distance: float
    saturation_share: float
    limit_share: float
    terminated_share: float
    final_terminated_share: float
    overestimation: float
    protocol: dict | None
    per_seed: dict
    data_per_seed: list | None = field(default=None, metadata={OMIT_DEFAULT: True})  # online runs:
                                        # transitions each seed's data holds (else not written)

    def as_json(self) -> dict:
        """metrics.json's entry (``data_per_seed`` only where it is set)."""
        return to_dict(self)

    @classmethod
    def from_json(cls, entry: dict) -> RunNumbers:
        """A metrics.json entry read back: what the report added beside (e.g. ``probe``) left
        out, a number a file written before it was recorded (e.g. ``protocol``) None."""
        return cls(**{f.name: entry.get(f.name) for f in fields(cls)})


def run_numbers(run: RunData, zero_return: float, cfg: ReportConfig) -> RunNumbers:
    """Table II cells of one setting x algorithm plus the per-seed values they rest on.

    Paper metrics (the paper's Appendix) on the seed-averaged curve; beside them the same
    metrics per seed (``seed_<name>``: their mean with ``interval``), the raw final return
    (mean and sample std over seeds), the final tip distance, the raw difference to doing
    nothing and the gain over it (``gain_over_zero_action``, None where
    ``gain_is_meaningful`` says the ratio says nothing), the shares of actions
    beyond the saturation bound and beyond the actuator's limits, the share of evaluation
    episodes that ended on the task's terms (the octopus's touch; over the window and at the
    last evaluation), and overestimation (mean Q minus realised discounted return) over the
    same final window.
    """
    ret, n_final = run.curve["return"], final_window(cfg.final_steps, run.eval_interval)
    try:
        m = curve_metrics(ret, run.eval_interval, cfg.final_steps, cfg.settle_eps)
        per_seed = [curve_metrics(r, run.eval_interval, cfg.final_steps, cfg.settle_eps) for r in ret]
    except ValueError as exc:
        raise DataError(f"{run.path}: {exc}: a shorter final window is `mlddpg report "
                        f"--final-steps N` (report.final_steps, now {cfg.final_steps})") from None
    final = lambda col: run.curve[col][:, -n_final:].mean(axis=1)  # noqa: E731
    raw = final("return")
    raw_mean, raw_std = float(raw.mean()), sample_std(raw)
    over = final("mean_q") - final("discounted_return")
    return RunNumbers(
        n_seeds=len(run.seeds), seeds=run.seeds,
        **m.as_dict(),
        **{f"seed_{k}": interval([p[k] for p in per_seed]) for k in PER_SEED},
        raw_final_return=raw_mean, raw_final_return_std=raw_std,
        over_zero_action=raw_mean - zero_return,
        gain_over_zero_action=gain_over_zero_action(raw_mean, zero_return)
        if gain_is_meaningful(zero_return, raw_std, raw_mean - zero_return) else None,
        final_distance=float(final("final_distance").mean()),
        saturation_share=float(final("saturation_share").mean()),
        limit_share=float(final("limit_share").mean()),
        terminated_share=float(final("terminated_share").mean()),
        final_terminated_share=float(run.curve["terminated_share"][:, -1].mean()),
        overestimation=float(over.mean()),
        protocol=protocol(run),
        per_seed={"raw_final_return": raw.tolist(),
                  "final_return": [p.final_return for p in per_seed],
                  "final_distance": final("final_distance").tolist()},
    )


def protocol(run: RunData) -> dict:
    """What two runs must share to be paired seed by seed: learning steps, evaluation interval,
    the ERD file and its prefix size."""
    return {"steps": int(run.steps[-1]), "eval_interval": run.eval_interval,
            "data": str(run.spec.get("data")), "size": int(run.spec["size"])}


def unlike(a: RunNumbers, b: RunNumbers) -> str | None:
    """Why runs ``a`` and ``b`` cannot be paired: the first ``protocol`` entry or the seeds that
    differ ("steps 2000 against 1000"); None where they match."""
    pa, pb = a.protocol or {}, b.protocol or {}
    for k in ("steps", "eval_interval", "data", "size"):
        if pa.get(k) != pb.get(k):
            return f"{k.replace('_', ' ')} {pa.get(k)} against {pb.get(k)}"
    if sorted(a.seeds) != sorted(b.seeds):
        return f"seeds {a.seeds} against {b.seeds}"
    return None


def raw_cell(n: RunNumbers) -> str:
    """The raw final return's cell: mean +- sample std over seeds (the mean alone for one)."""
    return mean_std_cell(n.raw_final_return, n.raw_final_return_std)


PAIRED_NUMBERS = ("raw_final_return", "final_return", "final_distance")


def paired(numbers: dict, cfg: ReportConfig, key: tuple, pair: tuple[str, str] = PAIRED,
           alike: bool = True) -> dict | None:
    """``pair[1]`` minus ``pair[0]`` (default ML-DDPG minus DDPG) on the same ERD, seed by seed,
    where the two runs are alike (``unlike``: the same steps, evaluation interval, ERD prefix
    and seeds; else None; ``alike=False``: the caller has matched them, on the seeds both
    ran): each number's ``interval`` of the per-seed differences, the percentile
    bootstrap beside it. For R_f also the difference of the two seed-averaged curves' R_f
    (Table II's cells), and whether its sign differs from the per-seed mean's: each seed's
    curve is normalised by its own worst value, the averaged curve by the average's."""
    if not all(a in numbers for a in pair):
        return None
    d, m = numbers[pair[0]], numbers[pair[1]]
    if alike and unlike(m, d) is not None:   # only like with like (the report says why not)
        return None
    common = [s for s in m.seeds if s in d.seeds]
    if not common:
        return None
    out: dict = {"n_pairs": len(common)}
    tag = "" if pair == PAIRED else f"/{pair[1]}-{pair[0]}"
    for i, name in enumerate(PAIRED_NUMBERS):
        diff = np.array([m.per_seed[name][m.seeds.index(s)] - d.per_seed[name][d.seeds.index(s)]
                         for s in common])
        rng = numpy_rng(cfg.seed, f"bootstrap/{'/'.join(map(str, key))}/{i}{tag}")
        out[name] = interval(diff, rng, cfg.bootstrap_samples)
    of_means = m.final_return - d.final_return
    out["final_return"]["of_seed_averaged_curves"] = of_means
    out["final_return"]["sign_differs"] = bool(np.sign(of_means) * np.sign(out["final_return"]["mean"]) < 0)
    return out
