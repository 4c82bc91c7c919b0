"""The report's representation study: layer-1 objectives paired on the same ERD and seeds.

For every (env, obs, size) with runs of ML-DDPG on layers pre-trained with other objectives
(``runs.folders.RunData.algo`` "mlddpg:OBJECTIVE"), beside DDPG, ML-DDPG (the paper's L_m) and the
random frozen layer: raw final return, tip distance, the paired difference to ``predictive``
with t-intervals (``report.stats.interval``), each objective's held-out loss, and the probes; then which probe
discriminates (the random layer's seed mean outside every learned layer's 95% interval).
"""

from __future__ import annotations

import numpy as np

from mlddpg.common.errors import DataError
from mlddpg.config.algorithms import label
from mlddpg.config.params import ReportConfig
from mlddpg.learn import pretrain
from mlddpg.report.stats import (
    interval,
    interval_cell,
    method_cell,
    number_cell,
    paired,
    raw_cell,
    sample_std,
)
from mlddpg.runs.folders import RunData

PROBES = ("r2", "next_r2", "few_r2", "noise_weight_share", "rank_0.001", "rank_0.01", "rank_0.1")
BASE, RANDOM = "mlddpg", "mlddpg-random"


def _studied(algos: dict) -> bool:
    return BASE in algos and any(a.startswith(BASE + ":") for a in algos)


def held_out_losses(runs: list[RunData]) -> dict:
    """(key, algo) -> its model's held-out pre-training loss per seed (the model's seed order)."""
    out = {}
    for r in runs:
        model = r.spec.get("model")
        if not model:
            continue
        try:
            held = pretrain.load(model).get("held_out")
        except DataError:
            continue
        if held:
            out[(r.key, r.algo)] = [float(v) for v in held["loss"]]
    return out


def pretraining_section(losses: dict) -> list[str]:
    """The paper's "model learning from different initialisations converged to similar optima"
    (Sec. IV-A): each model's held-out loss per seed, its mean +- sample std and the
    coefficient of variation (std / mean)."""
    if not losses:
        return []
    lines = ["", "## Pre-training from different initialisations", "",
             "Each model's loss on held-out ERD episodes, one value per seed (each seed its own "
             "initialisation and mini-batches, the same ERD prefix): the paper states that the "
             "model learning converged to similar optima.", "",
             "| env | obs | ERD | algo | seeds | held-out loss per seed | mean +- std | std / mean |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for (key, algo), v in losses.items():
        x, sd = np.asarray(v), sample_std(v)
        spread = f"{x.mean():.4g}" + ("" if sd is None else f" +- {sd:.2g}")
        cv = f"{sd / x.mean():.1%}" if sd is not None and x.mean() > 0 else "-"
        lines.append(f"| {key[0]} | {key[1]} | {key[2]} | {label(algo)} | {len(x)} | "
                     + ", ".join(f"{e:.4g}" for e in x) + f" | {spread} | {cv} |")
    return lines


def _rows(key, algos: dict, probes: dict, losses: dict, cfg: ReportConfig) -> list[str]:
    lines = []
    for algo, n in algos.items():
        d = paired(algos, cfg, key, (BASE, algo)) if algo != BASE else None
        pr = probes.get((key, algo), {})
        loss = losses.get((key, algo))
        cells = [raw_cell(n), number_cell(n.final_distance, 3),
                 interval_cell(d and d["raw_final_return"]), method_cell(d and d["raw_final_return"]),
                 "-" if loss is None else f"{np.mean(loss):.4g}"]
        cells += ["-" if pr.get(p) is None else f"{pr[p]:.3g}" if p.startswith("rank") else f"{pr[p]:.3f}"
                  for p in PROBES]
        cells.append("-" if pr.get("condition") is None else f"{pr['condition']:.3g}")
        lines.append(f"| {key[0]} | {key[1]} | {key[2]} | {label(algo)} | " + " | ".join(cells) + " |")
    return lines


def _discrimination(key, algos: dict, probes: dict) -> list[str]:
    """For each probe: does the random layer's seed mean lie outside every learned layer's
    95% t-interval over seeds? (No verdict where a learned layer has fewer than 3 seeds.)"""
    if (key, RANDOM) not in probes:
        return []
    lines = []
    for p in PROBES:
        rnd = probes[(key, RANDOM)].get(f"{p}_per_seed")
        if rnd is None:
            continue
        outside, small = [], False
        for algo in algos:
            seeds = probes.get((key, algo), {}).get(f"{p}_per_seed")
            if algo == RANDOM or seeds is None:
                continue
            m = interval(seeds)
            if m["ci_low"] is None:
                small = True
                continue
            outside.append(not m["ci_low"] <= float(np.mean(rnd)) <= m["ci_high"])
        verdict = "n < 3" if small else ("yes" if outside and all(outside) else "no")
        lines.append(f"| {key[0]} | {key[1]} | {key[2]} | {p} | {np.mean(rnd):.3f} | "
                     f"{sum(outside)} of {len(outside)} | {verdict} |")
    return lines


def section(table: dict, probes: dict, losses: dict, cfg: ReportConfig) -> list[str]:
    keys = [k for k, e in table.items() if _studied(e["algos"])]
    if not keys:
        return []
    lines = ["", "## Representation objectives, paired on the same ERD and seeds", "",
             "Raw final return (mean +- sample std over seeds), final tip distance, the paired "
             "difference to ML-DDPG with the paper's L_m (95% t-interval over seeds, n and method "
             "beside it; the values below n = 3), the objective's "
             "pre-training loss on held-out ERD episodes, and the probes of the actor's layer 1: "
             "r2 (the state, linear), next_r2 (the next state from [s, a]), few_r2 (the state from "
             "64 samples), noise weight share (o_unrelated), and the collapse probes: the learned "
             "state's effective rank at 1e-3, 1e-2 and 1e-1 of its largest singular value (of "
             "100 units; 1 where all units carry one signal) and its condition number (mean over "
             "the seeds where it is finite).", "",
             "| env | obs | ERD | algo | raw R | tip distance | minus L_m | n, interval | held-out loss | "
             + " | ".join(PROBES) + " | condition |", "|" + " --- |" * (10 + len(PROBES))]
    for key in keys:
        lines += _rows(key, table[key]["algos"], probes, losses, cfg)
    disc = [row for key in keys for row in _discrimination(key, table[key]["algos"], probes)]
    if disc:
        lines += ["", "Which probe discriminates: the random frozen layer's mean over seeds against "
                  "each learned layer's 95% t-interval over seeds (no verdict below 3 seeds).", "",
                  "| env | obs | ERD | probe | random layer | learned intervals it lies outside | "
                  "discriminates |", "| --- | --- | --- | --- | --- | --- | --- |", *disc]
    return lines
