"""`mlddpg sweep`: the stages of dvc.yaml as Ray tasks side by side (the ray extra)."""

from __future__ import annotations

from pathlib import Path

import typer

from mlddpg.cli.app import app, err, user_errors
from mlddpg.common.errors import UserError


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
        result = run_sweep(Path("."), err, address, only, retries)
    except KeyboardInterrupt:
        err.print("[bold red]interrupted[/]: every finished stage is written and in dvc.lock; "
                  "a new sweep runs the rest", highlight=False)
        raise typer.Exit(130) from None
    _print_result(result)
    if result.errors:
        raise typer.Exit(1)
