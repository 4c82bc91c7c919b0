"""The paper's octopus claims (its Sec. IV-B) measured on finished runs and their `mlddpg eval`.

    python studies/fidelity/octopus_claims.py [--runs data/runs] [--evals data/eval]

The paper says both algorithms learn within about 2,000 learning steps, reach the food in about
1.5 s, and still reach it after 2 s of random excitation. Per octopus run and seed this prints:
the first learning step whose greedy evaluation touched the food, the share of the last 10
evaluations that touched it, the actions the final policy needed to touch it (the seconds
follow from the [ours] 0.1 s per action, so they are not an independent check), the same after
the random excitation (`mlddpg eval`'s generalisation test), and how far the final policy's
commands go beyond the saturation bound (share of action components beyond +-5 std of the
data and the largest |command| in std units).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from mlddpg.report.stats import interval_cell
from mlddpg.report.studies import octopus
from mlddpg.runs.folders import load_evals, load_runs


def _first_touch(steps: np.ndarray, ended: np.ndarray) -> str:
    at = octopus.first_touch_step(steps, ended)
    return "never" if at is None else f"{at:,}"


def _episode(e: dict | None, warmup: int = 0) -> str:
    """"n actions" to the touch (after ``warmup`` random ones), or "no" when it never touched."""
    if e is None:
        return "-"
    return f"{e['steps'] - warmup} actions" if e["terminated"] else "no touch"


def rows(runs: list, evals: dict) -> list[str]:
    lines = ["| run | seed | first touch at step | last 10 evaluations touching | final policy "
             "| after 2 s random | beyond +-5 std | max abs command [std] |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in runs:
        finals, gen, warm = octopus.episodes(evals.get((r.key, r.algo)))
        for i, seed in enumerate(r.seeds):
            final = octopus.of_seed(finals, seed)
            after = octopus.of_seed(gen["seeds"], seed) if gen else None
            ended = r.curve["terminated_share"][i]
            sat = "-" if final is None else f"{final['saturation_share']:.2f}"
            top = "-" if final is None else f"{final['max_abs_action']:.1f}"
            lines.append(f"| {r.path.name} | {seed} | {_first_touch(r.steps, ended)} | "
                         f"{octopus.final_touch_share(ended):.1f} | {_episode(final)} | "
                         f"{_episode(after, warm)} | {sat} | {top} |")
    return lines


def summary(runs: list, evals: dict) -> list[str]:
    """Per octopus run, over its seeds: how many final policies touch the food and their
    actions to it (mean [95% t-interval], n the seeds that touched), the same after the random
    excitation, and the first learning step whose evaluation touched."""
    lines = ["| run | seeds | final policy touches | actions to the food | after 2 s random: touches "
             "| actions after the excitation | first touching evaluation [steps] |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for r in runs:
        c = octopus.run_claims(r, evals.get((r.key, r.algo)))
        touches = lambda xs: sum(x is not None for x in xs)  # noqa: E731
        lines.append(f"| {r.path.name} | {c['seeds']} | {touches(c['final'])} | "
                     f"{interval_cell(c['final_interval'], digits=0)} | {touches(c['after'])} | "
                     f"{interval_cell(c['after_interval'], digits=0)} | "
                     f"{interval_cell(c['first_interval'], digits=0)} ({len(c['first'])} touched) |")
    return lines


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", default="data/runs")
    ap.add_argument("--evals", default="data/eval", type=Path)
    args = ap.parse_args()
    runs = [r for r in load_runs(args.runs) if r.key[0] == "octopus"]
    evals = load_evals(args.evals, [r.path for r in runs])  # the report's rule: the run's own
    print("\n".join(rows(runs, evals) + [""] + summary(runs, evals)))


if __name__ == "__main__":
    main()
