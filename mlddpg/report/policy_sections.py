"""The report's sections on final policies and on what layer 1 learned: the saturation bound
against the action space, the final evaluations (`mlddpg eval`) and the representation probe."""

from __future__ import annotations

import numpy as np

from mlddpg.config.algorithms import label
from mlddpg.report.figures import size_label
from mlddpg.report.stats import number_cell as _fmt
from mlddpg.runs.folders import RunData


def order(r: RunData) -> tuple:
    return r.key[0], r.key[1] != "unrelated", r.key[2], r.algo


def limits_section(limits: dict, bound: float) -> list[str]:
    lines = ["", f"## The saturation bound (+-{bound:g} std of the data) against the action space", "",
             "| env | action | mean - bound std | mean + bound std | action space |",
             "| --- | --- | --- | --- | --- |"]
    for env, dims in limits.items():
        for i, (lo, hi, a, b) in enumerate(dims[:6]):
            lines.append(f"| {env} | {i + 1} | {lo:.3g} | {hi:.3g} | [{a:.3g}, {b:.3g}] |")
        if len(dims) > 6:
            lines.append(f"| {env} | 7-{len(dims)} | ... | ... | ... |")
    return lines


def evals_section(evals: dict, runs: list[RunData]) -> list[str]:
    missing = [r.path.name for r in sorted(runs, key=order) if (r.key, r.algo) not in evals]
    lines: list[str] = []
    if missing:
        lines += ["", "No final evaluation (`mlddpg eval RUN`, or report.evals) for: "
                  + ", ".join(missing) + "."]
    if not evals:
        return lines
    lines += ["", "## Final policies (`mlddpg eval`)", "",
              "One greedy episode per seed on the evaluation reference after the last learning step "
              "(Fig. 4 and the Rerun recording of each are beside its eval.json).", "",
              "| env | obs | ERD | algo | seeds | return (mean, min, max) | tip distance at the end |",
              "| --- | --- | --- | --- | --- | --- | --- |"]
    for (key, algo), e in sorted(evals.items(), key=lambda kv: (kv[0][0][0], kv[0][0][1] != "unrelated",
                                                                kv[0][0][2], kv[0][1])):
        r = [s["return"] for s in e["seeds"]]
        dist = [s["final_distance"] for s in e["seeds"] if s["final_distance"] is not None]
        dist = float(np.mean(dist)) if dist else float("nan")
        lines.append(f"| {key[0]} | {key[1]} | {size_label(key[2])} | {label(algo)} | {len(r)} | "
                     f"{np.mean(r):.1f} ({min(r):.1f}, {max(r):.1f}) | {_fmt(dist, 3)} |")
    return lines


def probe_section(probes: dict) -> list[str]:
    lines = ["", "## Representation probe", "",
              "R^2 of a linear fit from the learned first-layer state to the true internal state "
              "(mean over state dimensions and seeds) on ERD transitions outside the training "
              "prefix; for o_unrelated also the share of layer-1 weight magnitude on the noise "
              "inputs (on batch-normalised inputs; a layer that ignores its inputs' meaning gives "
              "the noise inputs' share of the inputs).", "",
              "| env | obs | ERD | algo | actor R^2 | critic R^2 | noise weight share | held out |",
              "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for (key, algo), pr in probes.items():
        lines.append(f"| {key[0]} | {key[1]} | {size_label(key[2])} | {label(algo)} | "
                     f"{pr['actor_r2']:.3f} | {pr['critic_r2']:.3f} | "
                     f"{_fmt(pr.get('noise_weight_share'), 3)} | "
                     f"{'yes' if pr['held_out'] else 'no (prefix tail)'} |")
    return lines
