"""The report's families of paired comparisons (Holm-corrected) and the rliable aggregate, both on
the raw final return of ML-DDPG minus DDPG (``report.families``, ``report.families``' default
one family of every paired setting; ``report.references``; docs/method.md#statistics)."""

from __future__ import annotations

import numpy as np

from mlddpg.common.seeding import numpy_rng
from mlddpg.config.algorithms import PAIRED, label
from mlddpg.config.params import ReportConfig
from mlddpg.report import aggregate as agg
from mlddpg.report.families import family, select
from mlddpg.report.stats import interval_cell

EVERY = "ML-DDPG - DDPG, every setting"


def setting_name(key: tuple) -> str:
    """A table key (env, obs, size) as ``report.families`` names it: ``env/obs/size``."""
    return "/".join(map(str, key))


def families(table: dict, cfg: ReportConfig) -> dict:
    """Per family, ``families.family`` of the settings it selects that have a paired comparison
    (the per-seed ML-DDPG minus DDPG raw final returns)."""
    diffs = {setting_name(k): e["paired"]["raw_final_return"]["values"]
             for k, e in table.items() if e.get("paired") is not None}
    wanted = ({f.name: f.settings for f in cfg.families} if cfg.families else {EVERY: ("*",)})
    out = {}
    for name, patterns in wanted.items():
        chosen = select(list(diffs), patterns)
        if chosen:
            out[name] = family({s: diffs[s] for s in chosen})
    return out


def scores(table: dict, zero: dict, cfg: ReportConfig) -> tuple[list[str], list[int], dict] | None:
    """The rectangular set: the settings with both algorithms on an env with a reference, the
    seeds common to all of them, and each algorithm's normalised per-seed raw final returns
    (seeds x settings); None where no setting or no common seed is left."""
    high = {r.env: r.high for r in cfg.references}
    keys = [k for k, e in table.items() if k[0] in high and set(PAIRED) <= set(e["algos"])]
    if not keys:
        return None
    common = sorted(set.intersection(*(set(table[k]["algos"][a].seeds) for k in keys
                                       for a in PAIRED)))
    if not common:
        return None
    mats = {}
    for a in PAIRED:
        cols = []
        for k in keys:
            n = table[k]["algos"][a]
            raw = [n.per_seed["raw_final_return"][n.seeds.index(s)] for s in common]
            cols.append(agg.normalised(raw, zero[k[0]][0], high[k[0]]))
        mats[a] = np.stack(cols, axis=1)
    return [setting_name(k) for k in keys], common, mats


def aggregate(table: dict, zero: dict, cfg: ReportConfig) -> dict | str | None:
    """rliable's IQM of each algorithm and ML-DDPG's probability of improvement over DDPG, on
    ``scores``' set; the one-line reason (a string) where rliable is missing; None where no
    rectangular set exists."""
    s = scores(table, zero, cfg)
    if s is None:
        return None
    tasks, seeds, mats = s
    out = agg.aggregate(mats[PAIRED[1]], mats[PAIRED[0]], numpy_rng(cfg.seed, "aggregate"),
                        cfg.aggregate_samples, names=(PAIRED[1], PAIRED[0]))
    return agg.MISSING if out is None else out | {"settings": tasks, "seeds": seeds}


def _p(v: float | None) -> str:
    return "-" if v is None else f"{v:.3g}"


def _family_lines(name: str, fam: dict) -> list[str]:
    lines = ["", f"**{name}** (m = {fam['m']}, Holm at a familywise {fam['alpha']:g}):", "",
             "| setting | n | mean [95% t-interval] | p | p (Holm) | Bonferroni-width interval "
             "| signs + / - (sign test p) |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for s, m in fam["members"].items():
        wide = m["bonferroni"]
        wide_cell = "-" if wide is None else (f"[{wide['ci_low']:+.3g}, {wide['ci_high']:+.3g}] "
                                              f"({100 * wide['level']:.2f}%)")
        sg = m["signs"]
        lines.append(f"| {s} | {m['n']} | {interval_cell(m)} | {_p(m['p'])} | {_p(m['p_holm'])} | "
                     f"{wide_cell} | {sg['positive']} / {sg['negative']} ({_p(sg['p'])}) |")
    return lines


def _aggregate_lines(a: dict | str | None) -> list[str]:
    if a is None:
        return []
    if isinstance(a, str):
        return ["", a + "."]
    poi, iqm = a["probability_of_improvement"], a["iqm"]
    cell = lambda d: f"{d['value']:.3f} [{d['ci_low']:.3f}, {d['ci_high']:.3f}]"  # noqa: E731
    return ["", f"Aggregate over {a['tasks']} settings x {len(a['seeds'])} seeds (rliable's "
            "metrics; scores normalised per setting, 0 = the zero-action return, 1 = the reward's "
            f"upper bound; {100 * a['level']:g}% {a['method']} intervals, {a['reps']} resamples): "
            f"IQM {label(PAIRED[1])} {cell(iqm[PAIRED[1]])}, {label(PAIRED[0])} "
            f"{cell(iqm[PAIRED[0]])}; probability that {label(PAIRED[1])} improves on "
            f"{label(PAIRED[0])} {cell(poi)}."]


def section(fams: dict, agg_result: dict | str | None) -> list[str]:
    """The report's lines: each family's table, then the aggregate."""
    if not fams and agg_result is None:
        return []
    lines = ["", "## Families of comparisons: ML-DDPG minus DDPG, raw final return", "",
             "Per setting the two-sided one-sample t-test of the per-seed paired differences "
             "(n - 1 degrees of freedom), its p-value unadjusted and Holm-adjusted within the "
             "family (`report.families`), the Bonferroni-width t-interval (simultaneous for the "
             "family's m settings) and the sign count with its exact sign test. A difference is "
             "distinguished from 0 only where its Holm-adjusted p is below the familywise level."]
    for name, fam in fams.items():
        lines += _family_lines(name, fam)
    return lines + _aggregate_lines(agg_result)
