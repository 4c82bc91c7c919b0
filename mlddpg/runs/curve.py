"""curve.csv, the learning curve a training run writes: its columns, writer and reader.

One row per (evaluation step, seed); the columns after step and seed are the fields of
``Measures``, what ``evaluate.rollout.Rollout.summary`` measures on each greedy evaluation
episode (its one definition: the header, the writer, the reader and the rollout all use it).
"""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

import numpy as np

from mlddpg.common.atomic import write_text
from mlddpg.common.errors import DataError


class Measures(NamedTuple):
    """One evaluation's numbers, in curve.csv's column order (``return_`` is column "return").
    Curves written before the last two existed read with NaN there."""

    return_: float            # undiscounted return of the greedy episode
    saturation_share: float   # action components beyond the saturation bound (+-5 std of the data)
    final_distance: float     # tip/target distance at the end (NaN: the plant has none)
    mean_q: float             # the critic's mean Q(o_t, a_t) along the episode
    discounted_return: float  # mean realised discounted return-to-go of the visited states
    limit_share: float        # commands beyond the actuator's own limits (the plant clips them)
    terminated_share: float   # episodes that ended on the task's own terms (the octopus: touch)


CURVE_COLUMNS = tuple(name.rstrip("_") for name in Measures._fields)
_OLDEST = 5


def write_curve(rows: list, path: Path) -> None:
    """rows: [step, seed, *Measures]; written atomically."""
    lines = ["step,seed," + ",".join(CURVE_COLUMNS)]
    lines += [f"{int(r[0])},{int(r[1])}," + ",".join(f"{v:.8g}" for v in r[2:]) for r in rows]
    write_text(path, "\n".join(lines) + "\n")


def read_rows(path: Path) -> np.ndarray:
    """Every row of curve.csv as numbers (step, seed, the measures; NaN where an older file
    lacks a column); DataError for a missing, foreign or empty file."""
    if not path.is_file():
        raise DataError(f"{path.parent}: run folder has no curve.csv (was it trained?)")
    lines = path.read_text().strip().splitlines()
    header = lines[0].split(",") if lines else []
    n_cols = len(header) - 2
    if n_cols < _OLDEST or header != ["step", "seed", *CURVE_COLUMNS[:n_cols]]:
        raise DataError(f"{path}: unexpected columns {header}")
    if len(lines) < 2:
        raise DataError(f"{path}: learning curve is empty")
    try:
        rows = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    except ValueError:
        raise DataError(f"{path}: learning curve has a non-numeric or missing cell") from None
    if rows.ndim != 2 or rows.shape[1] != len(header):
        raise DataError(f"{path}: learning curve rows must have {len(header)} cells")
    missing = len(CURVE_COLUMNS) - n_cols
    if missing:
        rows = np.concatenate((rows, np.full((len(rows), missing), np.nan)), axis=1)
    return rows


def is_empty(path: Path) -> bool:
    """A curve.csv with its header and no evaluation (a run trained with evaluation off)."""
    return path.is_file() and len(path.read_text().strip().splitlines()) == 1


def read_curve(path: Path) -> tuple[np.ndarray, list[int], dict[str, np.ndarray]]:
    """curve.csv -> (steps, seeds, column -> (n_seeds, n_evals)); DataError if ragged."""
    rows = read_rows(path)
    seeds = sorted({int(s) for s in rows[:, 1]})
    per_seed = [rows[rows[:, 1] == s] for s in seeds]
    if len({len(r) for r in per_seed}) != 1:
        raise DataError(f"{path}: curves of different lengths across seeds "
                        f"({', '.join(f'seed {s}: {len(r)}' for s, r in zip(seeds, per_seed))})")
    steps = per_seed[0][:, 0]
    if any(not np.array_equal(r[:, 0], steps) for r in per_seed):
        raise DataError(f"{path}: seeds were evaluated at different steps")
    if not np.allclose(np.diff(steps), steps[0]):
        raise DataError(f"{path}: evaluations are not evenly spaced")
    cols = {c: np.stack([r[:, 2 + i] for r in per_seed]) for i, c in enumerate(CURVE_COLUMNS)}
    return steps, seeds, cols


def write_members(src: Path, dst: Path, seeds: dict[int, int]) -> None:
    """The curve of some members of a batch: the rows of the batch's curve.csv ``src`` (its
    seed column holds each member's index) whose member is a key of ``seeds``, that column
    rewritten as the member's seed; every other cell as it was written (written atomically)."""
    lines = src.read_text().splitlines()
    out = [lines[0]]
    for line in lines[1:]:
        step, member, rest = line.split(",", 2)
        if int(member) in seeds:
            out.append(f"{step},{seeds[int(member)]},{rest}")
    write_text(dst, "\n".join(out) + "\n")
