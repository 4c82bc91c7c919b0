"""The run folders a report reads: run.json, curve.csv and the `mlddpg eval` results."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mlddpg.common.errors import DataError, UserError
from mlddpg.config.algorithms import run_algo
from mlddpg.runs import layout
from mlddpg.runs.curve import CURVE_COLUMNS, is_empty, read_curve
from mlddpg.runs.spec import read_run_json


@dataclass
class RunData:
    """One finished run: its spec and its learning curve as (n_seeds, n_evals) arrays."""

    path: Path
    spec: dict
    steps: np.ndarray
    curve: dict[str, np.ndarray]

    @property
    def key(self) -> tuple[str, str, int]:
        return self.spec["env"], self.spec["obs_type"], int(self.spec["size"])

    @property
    def algo(self) -> str:
        """The algorithm, "mlddpg:OBJECTIVE" for a layer 1 pre-trained with another objective
        than the paper's, "+LEARNER" for another learner than DDPG (runs are paired by (env,
        obs, size) and this)."""
        return run_algo(self.spec["algo"], self.spec.get("objective"), self.spec.get("learner"),
                        self.spec.get("train", {}).get("layer1_mode"))

    @property
    def mode(self) -> str:
        """How the run met its data: "offline" (a fixed ERD, the paper's protocol), "online"
        (`mlddpg train --online`, collecting while learning) or "replay" (`--replay`: offline
        on the data an online run collected; ``replay_of`` names that run)."""
        o = self.spec.get("online")
        return "offline" if o is None else "replay" if "replay_of" in o else "online"

    @property
    def evaluated(self) -> bool:
        """False for a run trained with evaluation off (its data named no env): no curve."""
        return len(self.steps) > 0

    @property
    def seeds(self) -> list[int]:
        return list(self.spec["seeds"])

    @property
    def eval_interval(self) -> int:
        return int(self.steps[0])


def _run(d: Path) -> RunData:
    """One run folder; DataError where it cannot be read."""
    info = d / layout.RUN
    if not info.is_file():
        raise DataError(f"{d}: run folder has no run.json (the run did not finish)")
    spec = read_run_json(info)
    if is_empty(d / layout.CURVE):   # trained with evaluation off: nothing but its data to judge it
        k = len(spec["seeds"])
        return RunData(d, spec, np.zeros(0), {c: np.zeros((k, 0)) for c in CURVE_COLUMNS})
    steps, seeds, cols = read_curve(d / layout.CURVE)
    if seeds != sorted(spec["seeds"]):
        raise DataError(f"{d}: curve.csv has seeds {seeds}, run.json {spec['seeds']}")
    order = [seeds.index(s) for s in spec["seeds"]]
    return RunData(d, spec, steps, {c: v[order] for c, v in cols.items()})


def load_runs(runs_dir: str | Path, skipped: list[str] | None = None) -> list[RunData]:
    """Every run folder under ``runs_dir`` (each immediate sub-folder is one run); several
    folders may be given separated by commas. A folder that cannot be read is a DataError, or,
    given a ``skipped`` list, left out with its one-line reason appended there."""
    roots = [Path(r) for r in str(runs_dir).split(",") if r]
    for root in roots:
        if not root.is_dir():
            raise UserError(f"runs folder {root} does not exist")
    runs = []
    folders = [p for root in roots for p in sorted(root.iterdir())
               if p.is_dir() and not p.name.startswith(".")]
    for d in folders:
        try:
            runs.append(_run(d))
        except DataError as exc:
            if skipped is None:
                raise
            skipped.append(str(exc))
    if not runs:
        raise UserError(f"runs folder {runs_dir} holds no runs"
                        + (f" that can be read ({'; '.join(skipped)})" if skipped else ""))
    return runs


def load_evals(evals_dir: str | Path, runs: list[Path]) -> dict[tuple, dict]:
    """`mlddpg eval` results of the given run folders, keyed like the table: ((env, obs, size),
    algo). Each run's comes from ``evals_dir/*/eval.json`` (the pipeline's), else from the run
    folder's own eval.json (`mlddpg eval RUN` writes there by default). An evaluation of any
    other run is not theirs and is left out."""
    root, out = Path(evals_dir), {}
    mine = {Path(r).resolve() for r in runs}
    found = sorted(root.glob("*/eval.json")) if root.is_dir() else []
    found += [Path(r) / layout.EVAL for r in runs if (Path(r) / layout.EVAL).is_file()]
    for path in found:
        e = read_run_json(path, ("run", "env", "obs_type", "size", "algo", "seeds"))
        if Path(e["run"]).resolve() not in mine and path.parent.resolve() not in mine:
            continue
        key = (e["env"], e["obs_type"], int(e["size"]))
        out.setdefault((key, run_algo(e["algo"], e.get("objective"), e.get("learner"),
                                      e.get("layer1_mode"))), e)
    return out
