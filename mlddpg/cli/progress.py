"""rich progress bars for the long loops (collection, pre-training, training)."""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator

from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    ProgressColumn,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)
from rich.text import Text

from mlddpg.cli.app import err


class RateColumn(ProgressColumn):
    """Items per second, with a unit."""

    def __init__(self, unit: str):
        super().__init__()
        self.unit = unit

    def render(self, task) -> Text:
        speed = task.finished_speed or task.speed
        return Text("" if speed is None else f"{speed:,.0f} {self.unit}/s", style="cyan")


@contextlib.contextmanager
def progress_bar(description: str, total: int, unit: str) -> Iterator[Callable[[int], None]]:
    columns = [TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
               RateColumn(unit), TimeElapsedColumn(), TimeRemainingColumn()]
    with Progress(*columns, console=err, transient=True) as bar:
        task = bar.add_task(description, total=total)
        yield lambda n: bar.advance(task, n)


@contextlib.contextmanager
def training_bar(run) -> Iterator[Callable[[int, float | None], None]]:
    """A training run's bar: steps, rate and the latest evaluation return."""
    columns = [TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
               RateColumn("steps"), TextColumn("eval return {task.fields[ret]}"),
               TimeElapsedColumn(), TimeRemainingColumn()]
    with Progress(*columns, console=err, transient=True) as bar:
        task = bar.add_task(f"{run.spec.algo} {run.spec.obs_type} {run.spec.size} seeds "
                            f"{','.join(map(str, run.spec.seeds))}", total=run.train.steps, ret="-")

        def advance(n: int, ret: float | None) -> None:
            bar.advance(task, n)
            if ret is not None:
                bar.update(task, ret=f"{ret:.1f}")

        yield advance
