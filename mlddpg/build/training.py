"""Running a built training run in its folder: the folder's lock (one writer), its state
(continue, start over, or refuse), the curve's evaluator, then THE training loop
(``learn.trainer.train``)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from mlddpg.build.offline_run import Built, curve_evaluator
from mlddpg.common.atomic import ensure_parent
from mlddpg.common.errors import UserError
from mlddpg.common.folder_lock import hold
from mlddpg.learn import checkpoint as checkpoints
from mlddpg.learn import trainer
from mlddpg.runs import layout
from mlddpg.runs.spec import TIMING

Resume = trainer.Resume  # how a run starts (afresh or from its checkpoint), for the CLI to fill

RUN_FILES = (layout.POLICY, layout.RUN, TIMING, layout.CURVE, checkpoints.NEWEST, checkpoints.PREVIOUS,
             layout.EVAL, "eval.rrd", "eval.png", "fig4.png", "representation.png")  # `mlddpg eval RUN`'s too


def prepare_run_folder(out: Path, resume: bool, force: bool) -> None:
    """A folder holding a checkpoint is continued (--resume) or started over (--force, which
    removes every file of the earlier run first), never overwritten by accident. A previous
    generation without its newest one (what `dvc repro` leaves of an interrupted stage: it
    removes the declared outputs) does not block a fresh start; it is removed."""
    if (out / checkpoints.NEWEST).exists() and not (resume or force):
        raise UserError(f"{out} holds a checkpoint of an earlier run: --resume continues it, "
                        "--force starts over")
    if not resume:
        (out / checkpoints.PREVIOUS).unlink(missing_ok=True)
        for stale in out.glob("policies/step-*.pt"):  # an earlier run's snapshots never mix in
            stale.unlink()
    if force and not resume:
        for name in RUN_FILES:
            (out / name).unlink(missing_ok=True)
        for stale in out.glob("data-s*.npz"):  # an online run's data
            stale.unlink()
    ensure_parent(out / layout.CURVE)


def train_in(b: Built, out: Path, how: trainer.Resume,
             progress: Callable[[int, float | None], None] | None = None, force: bool = False,
             evaluator: Callable[[Built], object] = curve_evaluator) -> None:
    """Train ``b`` in folder ``out`` (curve.csv, checkpoint.pt, policy.pt, run.json), holding
    the folder's lock from before its first file is touched to the end; ``evaluator`` makes
    the learning curve's (default the evaluation reference's, ``curve_evaluator``)."""
    with hold(out, "train"):
        prepare_run_folder(out, how.resume, force)
        trainer.train(b.run, b.source, evaluator(b), out, b.layer1, resume=how,
                      progress=progress, attach=b.attach)
