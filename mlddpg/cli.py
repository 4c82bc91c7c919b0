"""The ``mlddpg`` command line: parse, load the config, call one library function.

typer and rich are used only here. Every option defaults from params.yaml (``--params`` picks
another file); bad input is one line on stderr and exit code 2.
"""

from __future__ import annotations

import contextlib
import functools
import sys
from collections.abc import Callable, Iterator
from pathlib import Path

import typer
from rich.console import Console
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

from mlddpg.errors import SimulationError, UserError

app = typer.Typer(no_args_is_help=True, add_completion=False,
                  help="ML-DDPG (Munk, Kober, Babuska, CDC 2016) and DDPG on a fixed ERD.")
err = Console(stderr=True)



@app.callback()
def _root() -> None:
    """ML-DDPG (Munk, Kober, Babuska, CDC 2016) and DDPG on a fixed ERD."""


ParamsOpt = typer.Option(Path("params.yaml"), "--params", help="params file (defaults source)")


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
    with Progress(*columns, console=err, transient=False) as bar:
        task = bar.add_task(description, total=total)
        yield lambda n: bar.advance(task, n)


def user_errors(fn):
    """Turn a UserError into one line on stderr and exit code 2."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except UserError as exc:
            err.print(f"[bold red]error:[/] {exc}", highlight=False, soft_wrap=True)
            raise typer.Exit(2) from None
        except SimulationError as exc:
            err.print(f"[bold red]simulation error:[/] {exc}", highlight=False, soft_wrap=True)
            raise typer.Exit(1) from None

    return wrapper


def _params(path: Path):
    from mlddpg.config import load_params

    explicit = path != Path("params.yaml")
    return load_params(path if (explicit or path.exists()) else None)


@app.command()
@user_errors
def collect(
    env: str | None = typer.Option(None, help="benchmark: arm2"),
    size: int | None = typer.Option(None, help="number of transitions"),
    seed: int | None = typer.Option(None, help="seed of every random stream"),
    out: Path | None = typer.Option(None, help="output .npz"),
    params: Path = ParamsOpt,
) -> None:
    """Collect an Experience Replay Database with the Ornstein-Uhlenbeck random policy."""
    from mlddpg import erd
    from mlddpg.atomic import ensure_parent

    p = _params(params)
    c = p.collect
    env, size, seed = env or c.env, c.size if size is None else size, c.seed if seed is None else seed
    out = Path(out or c.out)
    p.env(env)
    if size <= 0:
        raise UserError(f"--size must be > 0, got {size}")
    ensure_parent(out)
    with progress_bar(f"collect {env} seed {seed}", size, "transitions") as advance:
        data = erd.collect(p, env, size, seed, progress=advance)
    erd.save(data, out)
    err.print(f"wrote {out}: {data.size} transitions, {data.meta['episodes']} episodes")


def main() -> None:  # pragma: no cover - console entry
    sys.exit(app())
