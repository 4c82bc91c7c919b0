"""Progress of the long loops (collection, pre-training, training, FQE): rich bars in a terminal;
without one (a log file, CI, a cluster job) a plain line to stderr every ``LOG_SECONDS`` with
the step, the rate and the time left, and one at the end."""

from __future__ import annotations

import contextlib
import time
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


LOG_SECONDS = 10.0
BAR_WIDTH = 20   # the bar and its columns fit 80 columns beside a short description


def _clock(seconds: float) -> str:
    m, s = divmod(int(round(seconds)), 60)
    h, m = divmod(m, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class LogLines:
    """Progress as plain lines: ``description: done/total unit, rate unit/s, elapsed, left``,
    at most one per ``every`` seconds (the first after ``every``) and one when finished."""

    def __init__(self, description: str, total: int, unit: str, every: float = LOG_SECONDS,
                 write: Callable[[str], None] | None = None, clock: Callable[[], float] = time.monotonic):
        self.description, self.total, self.unit, self.every = description, total, unit, every
        self.write = write or (lambda line: err.print(line, markup=False, highlight=False, soft_wrap=True))
        self.clock, self.done, self.extra = clock, 0, ""
        self.start = self.last = clock()

    def line(self) -> str:
        elapsed = self.clock() - self.start
        rate = self.done / elapsed if elapsed > 0 else 0.0
        left = (self.total - self.done) / rate if rate > 0 else None
        return (f"{self.description}: {self.done:,}/{self.total:,} {self.unit}, {rate:,.0f} {self.unit}/s, "
                f"{_clock(elapsed)} elapsed, {'?' if left is None else _clock(left)} left{self.extra}")

    def advance(self, n: int) -> None:
        self.done += n
        now = self.clock()
        if now - self.last >= self.every:
            self.last = now
            self.write(self.line())

    def finish(self) -> None:
        self.write(self.line())


@contextlib.contextmanager
def progress_bar(description: str, total: int, unit: str) -> Iterator[Callable[[int], None]]:
    if not err.is_terminal:
        log = LogLines(description, total, unit)
        yield log.advance
        log.finish()
        return
    columns = [TextColumn("{task.description}"), BarColumn(bar_width=BAR_WIDTH), MofNCompleteColumn(),
               RateColumn(unit), TimeElapsedColumn(), TimeRemainingColumn()]
    with Progress(*columns, console=err, transient=True) as bar:
        task = bar.add_task(description, total=total)
        yield lambda n: bar.advance(task, n)


def seeds_label(seeds) -> str:
    """Seeds as ranges: 0-9, or 0-2,5."""
    seeds, parts, i = sorted(seeds), [], 0
    while i < len(seeds):
        j = i
        while j + 1 < len(seeds) and seeds[j + 1] == seeds[j] + 1:
            j += 1
        parts.append(str(seeds[i]) if i == j else f"{seeds[i]}-{seeds[j]}")
        i = j + 1
    return ",".join(parts)


@contextlib.contextmanager
def training_bar(run) -> Iterator[Callable[[int, float | None], None]]:
    """A training run's bar: steps, rate and the latest evaluation return."""
    what = f"{run.spec.algo} {run.spec.obs_type} {run.spec.size} seeds {seeds_label(run.spec.seeds)}"
    if run.members is not None:
        what = f"{run.spec.algo} {run.spec.obs_type} {len(run.members)} members"
    if not err.is_terminal:
        log = LogLines(what, run.train.steps, "steps")

        def log_advance(n: int, ret: float | None) -> None:
            if ret is not None:
                log.extra = f", eval return {ret:.1f}"
            log.advance(n)

        yield log_advance
        log.finish()
        return
    columns = [TextColumn("{task.description}"), BarColumn(bar_width=BAR_WIDTH), MofNCompleteColumn(),
               RateColumn("steps"), TextColumn("R {task.fields[ret]}"),
               TimeElapsedColumn(), TimeRemainingColumn()]
    with Progress(*columns, console=err, transient=True) as bar:
        task = bar.add_task(what, total=run.train.steps, ret="-")

        def advance(n: int, ret: float | None) -> None:
            bar.advance(task, n)
            if ret is not None:
                bar.update(task, ret=f"{ret:.1f}")

        yield advance
