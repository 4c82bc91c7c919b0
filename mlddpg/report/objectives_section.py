"""The report's representation study: layer-1 objectives paired on the same ERD and seeds.

For every (env, obs, size) with runs of ML-DDPG on layers pre-trained with other objectives
(``runs.folders.RunData.algo`` "mlddpg:OBJECTIVE"), beside DDPG, ML-DDPG (the paper's L_m) and the
random frozen layer: raw final return, tip distance, the paired difference to ``predictive``
with bootstrap intervals, each objective's held-out loss, and the probes; then which probe
discriminates (the random layer's seed mean outside every learned layer's 95% interval).
"""

from __future__ import annotations

import numpy as np

from mlddpg.common.errors import DataError
from mlddpg.common.seeding import numpy_rng
from mlddpg.config.algorithms import label
from mlddpg.config.params import ReportConfig
from mlddpg.learn import pretrain
from mlddpg.report.stats import interval_cell, mean_interval, number_cell, paired
from mlddpg.runs.folders import RunData

PROBES = ("r2", "next_r2", "few_r2", "noise_weight_share")
BASE, RANDOM = "mlddpg", "mlddpg-random"


def _studied(algos: dict) -> bool:
    return BASE in algos and any(a.startswith(BASE + ":") for a in algos)


def held_out_losses(runs: list[RunData]) -> dict:
    """(key, algo) -> the mean over seeds of its model's held-out pre-training loss."""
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
            out[(r.key, r.algo)] = float(np.mean(held["loss"]))
    return out


def _rows(key, algos: dict, probes: dict, losses: dict, cfg: ReportConfig) -> list[str]:
    lines = []
    for algo, n in algos.items():
        d = paired(algos, cfg, key, (BASE, algo)) if algo != BASE else None
        pr = probes.get((key, algo), {})
        loss = losses.get((key, algo))
        cells = [f"{n['raw_final_return']:.1f} +- {n['raw_final_return_std']:.1f}",
                 number_cell(n["final_distance"], 3),
                 interval_cell(d and d["raw_final_return"]), "-" if loss is None else f"{loss:.4g}"]
        cells += ["-" if pr.get(p) is None else f"{pr[p]:.3f}" for p in PROBES]
        lines.append(f"| {key[0]} | {key[1]} | {key[2]} | {label(algo)} | " + " | ".join(cells) + " |")
    return lines


def _discrimination(key, algos: dict, probes: dict, cfg: ReportConfig) -> list[str]:
    """For each probe: does the random layer's seed mean lie outside every learned layer's
    95% interval over seeds?"""
    if (key, RANDOM) not in probes:
        return []
    lines = []
    for p in PROBES:
        rnd = probes[(key, RANDOM)].get(f"{p}_per_seed")
        if rnd is None:
            continue
        outside = []
        for algo in algos:
            seeds = probes.get((key, algo), {}).get(f"{p}_per_seed")
            if algo == RANDOM or seeds is None:
                continue
            rng = numpy_rng(cfg.seed, f"probe/{'/'.join(map(str, key))}/{algo}/{p}")
            _, lo, hi = mean_interval(seeds, rng, cfg.bootstrap_samples)
            outside.append(not lo <= float(np.mean(rnd)) <= hi)
        verdict = "yes" if outside and all(outside) else "no"
        lines.append(f"| {key[0]} | {key[1]} | {key[2]} | {p} | {np.mean(rnd):.3f} | "
                     f"{sum(outside)} of {len(outside)} | {verdict} |")
    return lines


def section(table: dict, probes: dict, losses: dict, cfg: ReportConfig) -> list[str]:
    keys = [k for k, e in table.items() if _studied(e["algos"])]
    if not keys:
        return []
    lines = ["", "## Representation objectives, paired on the same ERD and seeds", "",
             "Raw final return (mean +- std over seeds), final tip distance, the paired difference "
             "to ML-DDPG with the paper's L_m (bootstrap 95% interval over seeds), the objective's "
             "pre-training loss on held-out ERD episodes, and the probes of the actor's layer 1: "
             "r2 (the state, linear), next_r2 (the next state from [s, a]), few_r2 (the state from "
             "64 samples), noise weight share (o_unrelated).", "",
             "| env | obs | ERD | algo | raw R | tip distance | minus L_m | held-out loss | "
             + " | ".join(PROBES) + " |", "|" + " --- |" * (8 + len(PROBES))]
    for key in keys:
        lines += _rows(key, table[key]["algos"], probes, losses, cfg)
    disc = [row for key in keys for row in _discrimination(key, table[key]["algos"], probes, cfg)]
    if disc:
        lines += ["", "Which probe discriminates: the random frozen layer's mean over seeds against "
                  "each learned layer's 95% interval over seeds.", "",
                  "| env | obs | ERD | probe | random layer | learned intervals it lies outside | "
                  "discriminates |", "| --- | --- | --- | --- | --- | --- | --- |", *disc]
    return lines
