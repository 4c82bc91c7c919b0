"""The report: Table II, the extra normalisations, the paired comparison, Fig. 3, the probe, and
the objectives and online sections (``report.objectives_section``, ``report.online_section``).

The metrics are the paper's Appendix (``mlddpg.report.metrics``); every Table II cell is printed
beside the paper's; the probe answers the representation question of the paper's conclusion.
Everything here reads finished runs (``runs.folders``) and writes ``report.md``, PNG figures
(``report.figures``) and ``metrics.json``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mlddpg.common.atomic import write_text
from mlddpg.common.errors import DataError
from mlddpg.common.threads import RULE_THREADS, setup_threads
from mlddpg.config.algorithms import PAIRED, label
from mlddpg.config.params import Params, ReportConfig
from mlddpg.config.plants import file_safe
from mlddpg.data import erd as erd_mod
from mlddpg.envs.make import eval_episodes, make_builders, make_task, with_plant
from mlddpg.evaluate.probe import probe_run
from mlddpg.evaluate.rollout import zero_action_return
from mlddpg.learn.policy_file import load_policy
from mlddpg.report import (
    comparisons_section,
    fqe_section,
    learners_section,
    objectives_section,
    online_section,
    policy_sections,
)
from mlddpg.report.figures import fig3, online_curves, size_label
from mlddpg.report.paper_numbers import PAPER_TABLE2, headline_section, headlines
from mlddpg.report.policy_sections import order
from mlddpg.report.stats import RunNumbers, interval_cell, method_cell, paired, raw_cell, run_numbers, unlike
from mlddpg.report.stats import number_cell as _fmt
from mlddpg.runs import layout
from mlddpg.runs.folders import RunData, load_evals, load_runs

INTERVALS = ("Intervals: 95% t-interval of the mean over seeds (Student t, n - 1 degrees of "
             "freedom, on per-seed values or per-seed paired differences), n and the method beside "
             "each; below n = 3 the values themselves. +- is the sample standard deviation (ddof 1).")


def _table2(table: dict, cfg: ReportConfig) -> list[str]:
    lines = ["# mlddpg report", "",
             f"Metrics of the paper's Appendix (c = {cfg.final_steps} steps, eps = {cfg.settle_eps}); "
             "times in thousands of learning steps; `ours / paper`, on the seed-averaged curve as "
             "the paper defines them. Per seed: the same metric on each seed's own curve, their "
             "mean and interval. tau_s robust (ours): the settling band widened to twice the "
             "standard deviation of the final window's normalised returns, where that is wider "
             "than eps |R_f|.", "", INTERVALS, "",
             "## Table II", "",
             "| env | obs | ERD | algo | seeds | tau_rise | tau_s | R_f | tau_s robust | "
             "tau_rise per seed | tau_s per seed | R_f per seed | n, interval |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for key, algos in table.items():
        for algo, n in algos["algos"].items():
            paper = PAPER_TABLE2.get(key, {}).get(algo)
            cells = [_fmt(n.rise_time / 1000, 1), _fmt(n.settling_time / 1000, 1),
                     _fmt(n.final_return, 2)]
            if paper:
                cells = [f"{c} / {v:g}" for c, v in zip(cells, paper)]
            seeds = [interval_cell(n.seed_rise_time, 1000, 1),
                     interval_cell(n.seed_settling_time, 1000, 1),
                     interval_cell(n.seed_final_return, digits=2), method_cell(n.seed_rise_time)]
            lines.append(f"| {key[0]} | {key[1]} | {size_label(key[2])} | {label(algo)} | {n.n_seeds} | "
                         + " | ".join(cells) + f" | {_fmt(n.settling_time_robust / 1000, 1)} | "
                         + " | ".join(seeds) + " |")
    return lines


def _beyond(table: dict, cfg: ReportConfig) -> list[str]:
    lines = ["", "## Beyond the paper's normalisation", "",
              "The paper divides each curve by its own worst value, which rewards a run that collapses "
              "early. Here also: the raw final return (mean +- sample std over seeds), the final tip "
              "distance, the difference to doing nothing, R - R_zero with R_zero the zero-action "
              "return on the same reference, and in brackets the gain (R - R_zero) / |R_zero| (0 = "
              "no better than doing nothing, positive = better, for any sign of reward; on the arm "
              "1 = perfect; withheld where |R_zero| is below the returns' standard deviation over "
              "seeds, where the ratio would only measure how near 0 R_zero is), the share of "
              "action components beyond the "
              "saturation bound (beyond +-5 std of the data, the paper's penalty) and beyond the "
              "actuator's own limits (clipped by the plant), the share of evaluation episodes the "
              "task ended itself (the octopus: touching the food; over the window / at the last "
              "evaluation) and the critic's overestimation (mean Q minus realised discounted "
              f"return), all over the last {cfg.final_steps} steps.", "",
              "| env | obs | ERD | algo | raw R | tip distance [m] | R - R_zero (gain) | beyond +-5 "
              "| beyond limits | ended by the task | overestimation |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for key, algos in table.items():
        for algo, n in algos["algos"].items():
            lines.append(f"| {key[0]} | {key[1]} | {size_label(key[2])} | {label(algo)} | "
                         f"{raw_cell(n)} | "
                         f"{_fmt(n.final_distance, 3)} | {_zero_cell(n)} | "
                         f"{n.saturation_share:.3f} | {_fmt(n.limit_share, 3)} | "
                         f"{_fmt(n.terminated_share)} / {_fmt(n.final_terminated_share)} | "
                         f"{n.overestimation:.1f} |")
    return lines


def _zero_cell(n: RunNumbers) -> str:
    """R - R_zero and, in brackets, the gain (R - R_zero) / |R_zero|, or "ratio withheld"
    where |R_zero| is below the returns' spread (``stats.gain_is_meaningful``)."""
    gain = n.gain_over_zero_action
    return f"{n.over_zero_action:+.1f} ({'ratio withheld' if gain is None else f'{gain:.3f}'})"


def _paired_section(table: dict, zero: dict, cfg: ReportConfig) -> list[str]:
    lines = ["", "Zero-action return on the evaluation reference: "
              + ", ".join(f"{env} {v:.1f}" for env, (v, _) in zero.items()) + ". Episodes per "
              "seed in each evaluation (the curve's value is their mean return): "
              + ", ".join(f"{env} {e}" for env, (_, e) in zero.items()) + ".", "",
              "## Paired comparison: ML-DDPG minus DDPG, seed by seed on the same ERD", "",
              "Mean of the per-seed differences and its interval (positive return = ML-DDPG better; "
              "negative distance = ML-DDPG closer). Every learner seed of a setting learns from "
              "the same ERD, so no interval here carries the variation from one data set to "
              "another. metrics.json keeps the percentile bootstrap beside each interval.", "",
              "| env | obs | ERD | n, interval | raw final return | normalised R_f | final tip distance |",
              "| --- | --- | --- | --- | --- | --- | --- |"]
    flips = []
    for key, algos in table.items():
        p = algos.get("paired")
        if p is None:
            continue
        c = interval_cell
        lines.append(f"| {key[0]} | {key[1]} | {size_label(key[2])} | {method_cell(p['raw_final_return'])} | "
                     f"{c(p['raw_final_return'])} | {c(p['final_return'])} | {c(p['final_distance'])} |")
        if p["final_return"]["sign_differs"]:
            flips.append(f"{key[0]} {key[1]} {size_label(key[2])} (per seed "
                         f"{p['final_return']['mean']:+.3f}, seed-averaged curves "
                         f"{p['final_return']['of_seed_averaged_curves']:+.3f})")
    unpaired = [f"{key[0]} {key[1]} {size_label(key[2])} ({algos['unpaired']})"
                for key, algos in table.items() if algos.get("unpaired")]
    if unpaired:
        lines += ["", "Not paired, the two runs differ: " + "; ".join(unpaired) + "."]
    if flips:
        lines += ["", "The mean of the per-seed R_f differences and the difference of Table II's R_f "
                  "(on the seed-averaged curves) have opposite signs at " + "; ".join(flips) + ": "
                  "each seed's curve is normalised by its own worst value, the averaged curve by "
                  "the average's, so the two weight the seeds differently."]
    return lines


@dataclass(frozen=True)
class Parts:
    """What report.md is written from (``build_report`` gathers it)."""

    runs: list[RunData]
    table: dict
    zero: dict
    probes: dict
    evals: dict
    figures: list[str]
    limits: dict
    bound: float
    losses: dict
    online: list[str]
    heads: dict
    fqe: list[dict]
    unevaluated: list[RunData]
    study: dict
    families: dict
    aggregate: dict | str | None
    skipped: list[str]


def _markdown(x: Parts, cfg: ReportConfig) -> str:
    lines = (_table2(x.table, cfg) + _beyond(x.table, cfg) + _paired_section(x.table, x.zero, cfg)
             + comparisons_section.section(x.families, x.aggregate) + headline_section(x.heads)
             + policy_sections.limits_section(x.limits, x.bound)
             + policy_sections.evals_section(x.evals, x.runs) + policy_sections.probe_section(x.probes)
             + objectives_section.section(x.table, x.probes, x.losses, cfg)
             + objectives_section.pretraining_section(x.losses)
             + learners_section.section(x.table, x.study)
             + fqe_section.section(x.fqe, x.unevaluated))
    if x.skipped:
        lines += ["", "## Left out", ""] + [f"- {line}" for line in x.skipped]
    lines += ["", "## Figures", ""] + [f"![{f}]({f})" for f in x.figures] + x.online + [""]
    return "\n".join(lines)


def _run_params(params: Params, env: str, plant: dict | None) -> Params:
    """``params`` on the plant a run learned on (runs before run.json recorded it: as given)."""
    return params if plant is None else with_plant(params, env, plant)


def _zero_returns(runs: list[RunData], params: Params) -> dict[str, tuple[float, int]]:
    """(zero-action return, evaluation episodes per seed) per env, on the plant the runs
    learned on (run.json's ``plant``; runs written before it recorded one use the params
    file's)."""
    plants: dict[str, dict | None] = {}
    for r in runs:
        env, rec = r.key[0], r.spec.get("plant")
        if env in plants and plants[env] != rec:
            raise DataError(f"{r.path}: its plant differs from another {env} run's; report them apart")
        plants[env] = rec
    out = {}
    for env, rec in sorted(plants.items()):
        p = _run_params(params, env, rec)
        out[env] = (zero_action_return(env, p), eval_episodes(env, p))
    return out


def _limits(runs: list[RunData], params: Params, bound: float) -> dict[str, list[list[float]]]:
    """Per env, each action dimension's [mean - bound std, mean + bound std] of its data (in
    the actuator's units, from the first run's policy, an offline one where there is one)
    beside the action space [low, high]."""
    out = {}
    for r in sorted(runs, key=lambda r: (r.mode != "offline", order(r))):
        env = r.key[0]
        if env in out or not (r.path / layout.POLICY).is_file():
            continue
        pol, rec = load_policy(r.path), r.spec.get("plant")
        task = make_task(env, _run_params(params, env, rec), "eval")
        lo = np.broadcast_to(task.action_low, pol.action_mean.shape)
        hi = np.broadcast_to(task.action_high, pol.action_mean.shape)
        out[env] = [[float(m - bound * s), float(m + bound * s), float(a), float(b)]
                    for m, s, a, b in zip(pol.action_mean, pol.action_std, lo, hi)]
    return out


def _table(runs: list[RunData], zero: dict, cfg: ReportConfig, skipped: list[str]) -> dict:
    """Per setting each run's numbers and the paired comparison where the pair is alike
    (else ``unpaired``, the reason); a run too short for the final window is left out, its
    line appended to ``skipped``."""
    table: dict = {}
    for r in sorted(runs, key=order):
        try:
            numbers = run_numbers(r, zero[r.key[0]][0], cfg)
        except DataError as exc:
            skipped.append(str(exc))
            continue
        entry = table.setdefault(r.key, {"algos": {}})
        if r.algo in entry["algos"]:
            raise DataError(f"{r.path}: a second {r.algo} run for {r.key}")
        entry["algos"][r.algo] = numbers
    for key, entry in table.items():
        algos = entry["algos"]
        why = unlike(algos[PAIRED[1]], algos[PAIRED[0]]) if set(PAIRED) <= set(algos) else None
        if why:
            entry["unpaired"] = why
        entry["paired"] = None if why else paired(algos, cfg, key)
    return table


def _probes(runs: list[RunData], params: Params, cfg: ReportConfig) -> dict:
    probes, cache = {}, {}
    for r in sorted(runs, key=order):
        data_path = r.spec["data"]
        if data_path not in cache:
            cache[data_path] = erd_mod.load(data_path)
        rec = r.spec.get("plant")  # the plant the run learned on (its noise inputs' count)
        b = make_builders(r.key[0], _run_params(params, r.key[0], rec))[r.key[1]]
        noise = range(b.core_dim, b.core_dim + b.n_noise) if r.key[1] == "unrelated" else ()
        probes[(r.key, r.algo)] = probe_run(load_policy(r.path), cache[data_path], r.key[1],
                                            r.key[2], cfg.probe_samples, noise)
    return probes


def _metrics(table: dict, zero: dict, probes: dict) -> dict:
    metrics: dict = {"zero_action_return": {env: v for env, (v, _) in zero.items()},
                     "eval_episodes": {env: e for env, (_, e) in zero.items()}}
    for key, entry in table.items():
        node = metrics.setdefault(key[0], {}).setdefault(key[1], {}).setdefault(str(key[2]), {})
        for algo, n in entry["algos"].items():
            node[algo] = n.as_json()
            if (key, algo) in probes:
                node[algo]["probe"] = probes[(key, algo)]
        if entry["paired"] is not None:
            node["paired"] = entry["paired"]
    return metrics


def _online(runs: list[RunData], zero: dict, cfg: ReportConfig, out: Path) -> tuple[list[str], dict]:
    """The online section's lines (with its figures written) and its metrics."""
    tab = online_section.table(runs, zero, cfg)
    envs = sorted({r.key[0] for r in runs})
    figures = [f"figures/online-{file_safe(env)}.png" for env in envs]
    for env, name in zip(envs, figures):
        online_curves(runs, env, out / name)
    return online_section.section(tab, cfg, figures), online_section.metrics(tab)


def build_report(runs_dir: str | Path, out: str | Path, params: Params, cfg: ReportConfig,
                 probe: bool = True) -> dict:
    """Read every run under ``runs_dir``; write report.md, figures/fig3-<env>.png and
    metrics.json in ``out``. The `mlddpg eval` results in ``cfg.evals`` join the report only
    for the runs it reports on. Online and replay runs (``RunData.mode``) have a section of
    their own (``report.online_section``). One thread: the probe's fits are then the same
    bits on every machine of a kind."""
    setup_threads(RULE_THREADS)
    skipped: list[str] = []
    found, out = load_runs(runs_dir, skipped), Path(out)
    everything = [r for r in found if r.evaluated]   # the rest: judged by FQE alone
    runs = [r for r in everything if r.mode == "offline"]
    zero = _zero_returns(everything, params)
    table = _table(runs, zero, cfg, skipped)
    if runs and not table:
        raise DataError("no run can be reported: " + "; ".join(skipped))
    runs = [r for r in runs if r.algo in table.get(r.key, {}).get("algos", {})]  # the short left out
    probes = _probes(runs, params, cfg) if probe else {}
    envs = sorted({r.key[0] for r in runs})
    figures = [f"figures/fig3-{file_safe(env)}.png" for env in envs]
    for env, name in zip(envs, figures):
        fig3(runs, env, out / name)
    bound = float(found[0].spec.get("train", {}).get("saturation_bound",
                                                          params.train.saturation_bound))
    limits = _limits(everything, params, bound)
    online_lines, online_metrics = _online([r for r in everything if r.mode != "offline"], zero,
                                           cfg, out)
    metrics = _metrics(table, zero, probes) | {"saturation_limits": limits}
    fams = comparisons_section.families(table, cfg)
    aggregate = comparisons_section.aggregate(table, zero, cfg)
    if fams:
        metrics["families"] = fams
    if isinstance(aggregate, dict):
        metrics["aggregate"] = aggregate
    if skipped:
        metrics["left_out"] = skipped
    if heads := headlines(table):
        metrics["headline_percentages"] = heads
    if online_metrics:
        metrics["online"] = online_metrics
    study = learners_section.pairs(table, cfg)
    if study:
        metrics["study"] = learners_section.metrics(study)
    fqe_docs = fqe_section.load(cfg.fqe, found)
    if fqe_docs:
        metrics["fqe"] = fqe_section.metrics(fqe_docs)
    write_text(out / "metrics.json", json.dumps(metrics, indent=2) + "\n")
    evals = load_evals(cfg.evals, [r.path for r in runs])
    losses = objectives_section.held_out_losses(runs)
    parts = Parts(runs, table, zero, probes, evals, figures, limits, bound, losses, online_lines,
                  heads, fqe_docs, [r for r in found if not r.evaluated], study, fams, aggregate,
                  skipped)
    write_text(out / "report.md", _markdown(parts, cfg))
    return metrics
