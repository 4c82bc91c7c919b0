"""Summarise the decisive comparison (studies/fidelity/fidelity.sh dec-*, docs/method.md's
Endpoints): ML-DDPG as published against (a) the paper's DDPG and (b) DDPG with a fixed input
standardisation, 10 seeds, eight arm settings.

    python studies/fidelity/normalisation_table.py [--fidelity data/fidelity]
        [--out docs/results/fidelity/normalisation] [--params params.yaml]

Writes OUT/summary.md (the tables), OUT/summary.json (every per-seed value and every number of
the tables) and OUT/curves.png (seed-mean learning curves of the three per setting). The
numbers are ``mlddpg.report.studies.normalisation``'s.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from mlddpg.common.atomic import write_text
from mlddpg.config.params import ReportConfig, load_params
from mlddpg.evaluate.rollout import zero_action_return
from mlddpg.report.figures import mean_curves
from mlddpg.report.paper_numbers import headline
from mlddpg.report.stats import interval_cell, run_numbers, spread_cell
from mlddpg.report.studies import normalisation as nm
from mlddpg.runs.folders import load_runs


def _experiments(fid: Path) -> dict[str, tuple[int, str | None, bool]]:
    """Experiment folder -> (ERD seed, obs or None for every obs, fixed standardisation)."""
    out = {}
    for obs in ("unrelated", "redundant"):
        out[f"dec-erd0-{obs}"] = (0, obs, False)
        out[f"dec-fixed-{obs}"] = (0, obs, True)
    for e in (1, 2):
        out[f"dec-erd{e}"], out[f"dec-erd{e}-fixed"] = (e, "unrelated", False), (e, "unrelated", True)
    return {k: v for k, v in out.items() if (fid / k / "data" / "runs").is_dir()}


def _variant(run, fixed: bool) -> str:
    placement = run.spec.get("network", {}).get("bn_placement", "input")
    if (placement == "fixed") != fixed:
        sys.exit(f"{run.path}: bn_placement {placement!r}, not what its experiment sets")
    return nm.ML if run.algo == nm.ML else ("ddpg-fixed" if fixed else "ddpg")


def load(fid: Path, zero: float, cfg: ReportConfig) -> tuple[dict, dict, dict]:
    """cells (setting -> variant -> {"seeds", "values"}), Table II cells (setting -> variant
    -> (tau_rise, tau_s, R_f)) and the runs themselves (for the curves)."""
    cells, tables, runs = {}, {}, {}
    for name, (erd, obs, fixed) in _experiments(fid).items():
        for run in load_runs(fid / name / "data" / "runs"):
            if not run.spec["data"].endswith(f"-s{erd}.npz") or run.key[1] != obs:
                sys.exit(f"{run.path}: not ERD {erd} {obs}")
            s, v = (erd, obs, run.key[2]), _variant(run, fixed)
            n = run_numbers(run, zero, cfg)
            cells.setdefault(s, {})[v] = {"seeds": run.seeds, "values": nm.per_seed(n)}
            tables.setdefault(s, {})[v] = (n.rise_time, n.settling_time, n.final_return)
            runs.setdefault(s, {})[v] = run
    return cells, tables, runs


def load_why(fid: Path, zero: float, cfg: ReportConfig) -> dict:
    """The why-* experiments' DDPG runs (30K o_unrelated of ERD 0), each checked to carry its
    change and nothing else of the batch-norm options."""
    out = {}
    for name in nm.WHY:
        runs = fid / name / "data" / "runs"
        if not runs.is_dir():
            continue
        (run,) = load_runs(runs)
        if run.key != ("arm2", *nm.WHY_SETTING[1:]) or not run.spec["data"].endswith("-s0.npz"):
            sys.exit(f"{run.path}: not ERD 0 {nm.WHY_SETTING[1]} {nm.WHY_SETTING[2]}")
        out[name] = {"seeds": run.seeds, "values": nm.per_seed(run_numbers(run, zero, cfg)),
                     "network": run.spec.get("network", {})}
    return out


def why_lines(w: dict) -> list[str]:
    if not w:
        return []
    gap = w.get("gap")
    lines = ["", "## Why batch norm costs DDPG: one change at a time (30K o_unrelated, ERD 0)", "",
             "Each change alone on the paper's DDPG, 10 seeds paired with its defaults (the row "
             "(a) above) and with the fixed standardisation (b); 95% t-intervals over seeds. "
             + ("" if gap is None else f"The whole gap, (b) minus (a): {interval_cell(gap)} (n = "
                f"{gap['n']})."), "",
             "| change | raw final return | change - (a) | (b) - change |", "| --- | --- | --- | --- |"]
    for name, label in nm.WHY.items():
        if name in w:
            r = w[name]
            lines.append(f"| {label} | {interval_cell(r['level'], signed=False, digits=1)} | "
                         f"{interval_cell(r['effect'])} | {interval_cell(r['left'])} |")
    return lines


def _p(v) -> str:
    return "-" if v is None else f"{v:.3g}"


def primary_lines(fams: dict) -> list[str]:
    lines = ["| setting | n | baseline | ML-DDPG - baseline, raw final return [95% t] | p | "
             "p (Holm) | Bonferroni-width interval | signs + / - |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for letter, fam in fams.items():
        for s, m in fam["members"].items():
            w = m["bonferroni"]
            lines.append(f"| {s} | {m['n']} | ({letter}) | {interval_cell(m)} | {_p(m['p'])} | "
                         f"{_p(m['p_holm'])}{' *' if m['rejected'] else ''} | "
                         f"[{w['ci_low']:+.3g}, {w['ci_high']:+.3g}] | "
                         f"{m['signs']['positive']} / {m['signs']['negative']} |")
    return lines


def side_by_side_lines(fams: dict, tables: dict) -> list[str]:
    """Both baselines in one row per setting: each co-primary difference with its Holm p, and
    Table II's final-return column (R_f of the seed-averaged curves) of all three."""
    lines = ["| setting | ML-DDPG - (a) the paper's DDPG | p (Holm) | ML-DDPG - (b) fixed "
             "standardisation | p (Holm) | R_f: ML-DDPG / (a) / (b) |",
             "| --- | --- | --- | --- | --- | --- |"]
    for s in nm.SETTINGS:
        name = nm.setting_name(s)
        a, b = (fams.get(k, {}).get("members", {}).get(name) for k in ("a", "b"))
        if a is None or b is None:
            continue
        rf = " / ".join(f"{tables[s][v][2]:.3f}" for v in nm.VARIANTS)
        lines.append(f"| {name} | {interval_cell(a)} | {_p(a['p_holm'])} | {interval_cell(b)} | "
                     f"{_p(b['p_holm'])} | {rf} |")
    return lines


def level_lines(cells: dict, tables: dict) -> list[str]:
    lines = ["| setting | learner | seeds | raw final return | tau_rise | tau_s | R_f | "
             "final tip distance [m] |", "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for s in nm.SETTINGS:
        for v in nm.VARIANTS:
            if v not in cells.get(s, {}):
                continue
            c, t = cells[s][v], tables[s][v]
            lines.append(f"| {nm.setting_name(s)} | {nm.LABELS[v]} | {len(c['seeds'])} | "
                         f"{spread_cell(c['values']['raw_final_return'])} | {t[0] / 1000:.1f} | "
                         f"{t[1] / 1000:.1f} | {t[2]:.3f} | "
                         f"{spread_cell(c['values']['final_distance'], 3)} |")
    return lines


def secondary_lines(sec: dict) -> list[str]:
    lines = ["| setting | baseline | tau_rise, seed-averaged curves | tau_rise per seed | "
             "R_f, seed-averaged curves | R_f per seed | final tip distance [m] |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for letter, by in sec.items():
        for s, m in by.items():
            rise = m.get("rise_time_of_means")
            rf = m.get("final_return_of_means")
            lines.append(f"| {s} | ({letter}) | {'-' if rise is None else f'{rise:+.1f}'} | "
                         f"{interval_cell(m['seed_rise_time'], digits=1, signed=True)} | "
                         f"{'-' if rf is None else f'{rf:+.3f}'} | "
                         f"{interval_cell(m['seed_final_return'], digits=3, signed=True)} | "
                         f"{interval_cell(m['final_distance'], digits=3, signed=True)} |")
    return lines


def headline_lines(tables: dict) -> tuple[list[str], dict]:
    """The paper's Sec. IV-A percentages with each baseline in DDPG's place."""
    lines = ["| obs | baseline | final performance | rise | settling |", "| --- | --- | --- | --- | --- |"]
    out: dict = {}
    for obs in ("unrelated", "redundant"):
        for letter, base in nm.BASELINES.items():
            keys = [(0, obs, n) for n in (15000, 30000, 90000)]
            if not all(k in tables and {nm.ML, base} <= set(tables[k]) for k in keys):
                continue
            h = headline({(k[2], a): tables[k][v] for k in keys
                          for a, v in (("ddpg", base), ("mlddpg", nm.ML))})
            out.setdefault(obs, {})[letter] = h
            cells = ["-" if h[x] is None else f"{h[x]:+.1f}%"
                     for x in ("final_performance", "rise", "settling")]
            lines.append(f"| {obs} | ({letter}) | " + " | ".join(cells) + " |")
    return lines, out


def _agg_lines(a) -> list[str]:
    if a is None:
        return ["No rectangular set (every variant on the six ERD-0 settings with the same seeds)."]
    if isinstance(a, str):
        return [a + "."]
    lines = [f"Settings: {', '.join(a['settings'])}; scores (R - R_zero) / (R_high - R_zero), "
             f"R_zero = {a['zero_action_return']:.1f} (the zero-action return), R_high = "
             f"{a['upper_reference']:g} (params report.references); 95% stratified percentile "
             f"bootstrap intervals, {a['a']['reps']} resamples.", "",
             "| comparison | IQM, ML-DDPG | IQM, baseline | P(ML-DDPG > baseline) |",
             "| --- | --- | --- | --- |"]
    cell = lambda d: f"{d['value']:.3f} [{d['ci_low']:.3f}, {d['ci_high']:.3f}]"  # noqa: E731
    for letter, base in nm.BASELINES.items():
        r = a[letter]
        lines.append(f"| {nm.LABELS[base]} | {cell(r['iqm'][nm.ML])} | "
                     f"{cell(r['iqm'][base])} | {cell(r['probability_of_improvement'])} |")
    return lines


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    return x.tolist() if hasattr(x, "tolist") else x


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fidelity", type=Path, default=Path("data/fidelity"))
    ap.add_argument("--out", type=Path, default=Path("docs/results/fidelity/normalisation"))
    ap.add_argument("--params", type=Path, default=Path("params.yaml"), help="the plant's constants")
    args = ap.parse_args()
    params, cfg = load_params(args.params), ReportConfig()
    zero = zero_action_return("arm2", params)
    cells, tables, runs = load(args.fidelity, zero, cfg)
    if not cells:
        sys.exit(f"no dec-* experiments under {args.fidelity} (studies/fidelity/fidelity.sh dec-...)")
    fams, sec = nm.primary(cells), nm.secondary(cells, tables)
    high = next((r.high for r in params.report.references if r.env == "arm2"), 0.0)
    erds = nm.over_erds(cells)
    agg_result = nm.aggregates(cells, zero, params.report.aggregate_samples, high)
    head, heads = headline_lines(tables)
    changed = load_why(args.fidelity, zero, cfg)
    why = nm.why(cells, changed)
    args.out.mkdir(parents=True, exist_ok=True)
    panels = {nm.setting_name(s): {nm.LABELS[v]: (r.steps, r.curve["return"])
                                   for v, r in runs[s].items()} for s in nm.SETTINGS if s in runs}
    mean_curves(panels, args.out / "curves.png")
    md = (["# The decisive comparison: ML-DDPG as published against two DDPG baselines", "",
           "Co-primary endpoints (docs/method.md, Endpoints): per setting, the per-seed paired "
           "difference of the raw final return, its 95% t-interval (n - 1 df), the two-sided "
           "t-test's p, Holm-adjusted within each baseline's family of the eight settings (* : "
           "adjusted p < 0.05), the Bonferroni-width interval and the sign count.", "",
           nm.headline_sentence(fams) if {"a", "b"} <= set(fams) else "", ""]
          + primary_lines(fams) + ["", "## Both baselines side by side", ""]
          + side_by_side_lines(fams, tables) + ["", "## Levels", ""] + level_lines(cells, tables)
          + ["", "## Secondary endpoints (uncorrected; tau_rise in thousands of steps)", ""]
          + secondary_lines(sec) + ["", "## 30K o_unrelated over ERDs 0-2", ""]
          + [f"- ({k}) {v['mean']:+.1f} [{v['ci_low']:+.1f}, {v['ci_high']:+.1f}] "
             f"({v['method']}, {v['groups']} ERDs, n = {v['n']}); t-interval over the ERD means "
             f"{interval_cell(v['over_groups'])}" for k, v in erds.items()]
          + ["", "## The paper's headline percentages with each baseline as DDPG", ""] + head
          + why_lines(why)
          + ["", "## Aggregate (rliable; exploratory)", ""] + _agg_lines(agg_result)
          + ["", "![curves](curves.png)", ""])
    write_text(args.out / "summary.md", "\n".join(md))
    doc = {"zero_action_return": zero, "cells": {nm.setting_name(s): c for s, c in cells.items()},
           "table2": {nm.setting_name(s): t for s, t in tables.items()}, "primary": fams,
           "secondary": sec, "over_erds": erds, "headline_percentages": heads,
           "aggregate": agg_result, "why": why,
           "why_runs": changed}
    write_text(args.out / "summary.json", json.dumps(_jsonable(doc), indent=1) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
