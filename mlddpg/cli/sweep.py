"""`mlddpg sweep`: the stages of dvc.yaml as Ray tasks side by side (the ray extra)."""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import typer
from rich.console import Group
from rich.live import Live
from rich.table import Table
from rich.text import Text

from mlddpg.cli.app import app, err, user_errors
from mlddpg.common.errors import UserError

STYLE = {"done": "green", "skipped": "dim", "running": "yellow", "failed": "bold red",
         "blocked": "red", "waiting": "dim"}


def view(result, started: dict[str, float]) -> Group:
    """The sweep's state: a count per state, then each running, failed or blocked stage."""
    counts = "  ".join(f"[{STYLE[s]}]{s} {result.count(s)}[/]" for s in STYLE if result.count(s))
    table = Table(box=None, show_header=False, pad_edge=False)
    for name, state in result.state.items():
        if state in ("running", "failed", "blocked"):
            t = time.time() - started[name] if state == "running" else result.seconds.get(name, 0)
            table.add_row(Text(state, style=STYLE[state]), name, f"{t:.0f} s")
    return Group(Text.from_markup(f"sweep: {counts}"), table)


@contextmanager
def live_view() -> Iterator:
    """What ``pipeline.ray_tasks.run_sweep`` is handed: a live table on stderr."""
    with Live(Text(""), console=err, refresh_per_second=2) as live:
        yield lambda result, started: live.update(view(result, started))


def _print_result(result) -> None:
    for name, calls in result.resumed.items():
        err.print(f"stage {name}: resumed from its checkpoint after a lost worker "
                  f"({'; '.join(calls)})", highlight=False, soft_wrap=True)
    for name, why in result.errors.items():
        err.print(f"[bold red]stage failed:[/] {name}: {why}", highlight=False, soft_wrap=True)
    blocked = result.count("blocked")
    err.print(f"sweep: {result.count('done')} ran, {result.count('skipped')} skipped, "
              f"{result.count('failed')} failed" + (f", {blocked} not run (upstream failed)"
                                                     if blocked else ""))


@app.command()
@user_errors
def sweep(
    address: str | None = typer.Option(None, help="a running Ray cluster to join (e.g. "
                                       "ray://head:10001 or head:6379) [default: a local Ray "
                                       "on this machine's cores]"),
    only: str | None = typer.Option(None, help="a glob over dvc.yaml's stage names: those "
                                    "stages and what they depend on [default: every stage]"),
    retries: int = typer.Option(2, help="retries of a stage whose worker process died"),
) -> None:
    """The stages of dvc.yaml on params.yaml, as `dvc repro` runs them, as Ray tasks side by
    side; outputs at the same paths and recorded in dvc.lock. Needs the ray extra."""
    try:
        from mlddpg.pipeline.ray_tasks import run_sweep
    except ImportError as exc:
        raise UserError(f"mlddpg sweep needs Ray and DVC: pip install -e '.[ray]' ({exc})") from None
    if retries < 0:
        raise UserError("--retries must be >= 0")
    if not Path("dvc.yaml").is_file():
        raise UserError("no dvc.yaml here: run mlddpg sweep in the project's root")
    try:
        result = run_sweep(Path("."), live_view, address, only, retries)
    except KeyboardInterrupt:
        err.print("[bold red]interrupted[/]: every finished stage is written and in dvc.lock; "
                  "a new sweep runs the rest", highlight=False)
        raise typer.Exit(130) from None
    _print_result(result)
    if result.errors:
        raise typer.Exit(1)
