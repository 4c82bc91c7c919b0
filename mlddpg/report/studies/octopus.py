"""The paper's octopus claims (its Sec. IV-B) as numbers (studies/fidelity/octopus_claims.py,
docs/results/fidelity.md 3.4): the first learning step whose greedy evaluation touched the food,
the share of the last evaluations that touched it, and the actions the final policy needs to
touch it, before and after `mlddpg eval`'s random excitation, with ``report.stats.interval``'s
95% t-intervals over seeds (docs/method.md#statistics)."""

from __future__ import annotations

import numpy as np

from mlddpg.report.stats import interval
from mlddpg.runs.folders import RunData

FINAL_EVALS = 10   # "the last 10 evaluations"


def first_touch_step(steps: np.ndarray, ended: np.ndarray) -> int | None:
    """The learning step of the first evaluation that touched the food (``ended`` > 0: its
    terminated share); None if none did."""
    hits = np.flatnonzero(ended > 0)
    return int(steps[hits[0]]) if len(hits) else None


def final_touch_share(ended: np.ndarray, last: int = FINAL_EVALS) -> float:
    """The share of the ``last`` evaluations that touched the food."""
    return float((ended[-last:] > 0).mean())


def of_seed(entries: list[dict], seed: int) -> dict | None:
    """The entry of ``seed`` in an eval.json list of per-seed results."""
    return next((s for s in entries if s["seed"] == seed), None)


def episodes(ev: dict | None) -> tuple[list[dict], dict | None, int]:
    """A run's eval.json: its final per-seed entries, the generalisation test (or None) and
    that test's random actions."""
    gen = ev.get("generalisation") if ev else None
    return (ev["seeds"] if ev else []), gen, (gen["random_actions"] if gen else 0)


def actions_to_touch(e: dict | None, warmup: int = 0) -> float | None:
    """The greedy actions an evaluation episode took to touch the food after ``warmup`` random
    ones; None without an episode or without a touch."""
    return float(e["steps"] - warmup) if e is not None and e["terminated"] else None


def run_claims(run: RunData, ev: dict | None) -> dict:
    """One octopus run over its seeds: the actions to the food of each seed's final policy and
    after the excitation (None: no touch), each learner seed's first touching evaluation
    (seeds that never touched left out), and an ``interval`` of each over the seeds that
    touched."""
    finals, gen, warm = episodes(ev)
    final = [actions_to_touch(of_seed(finals, seed)) for seed in run.seeds]
    after = [actions_to_touch(of_seed(gen["seeds"], seed) if gen else None, warm) for seed in run.seeds]
    first = [at for e in run.curve["terminated_share"]
             if (at := first_touch_step(run.steps, e)) is not None]
    touched = lambda xs: [x for x in xs if x is not None]  # noqa: E731
    return {"seeds": len(run.seeds), "final": final, "after": after, "first": first,
            "final_interval": interval(touched(final)), "after_interval": interval(touched(after)),
            "first_interval": interval(first)}
