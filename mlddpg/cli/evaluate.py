"""`mlddpg eval`: each seed's final policy on the evaluation reference (eval.json, Fig. 4, .rrd)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import typer

from mlddpg.cli.app import ParamsOpt, app, err, load_params, override, threads_for, threads_opt, user_errors
from mlddpg.cli.help import default


@app.command("eval")
@user_errors
def eval_(
    run_dir: Path = typer.Argument(..., help="run folder (holds policy.pt)"),
    rrd: Path | None = typer.Option(None, help="Rerun recording (default OUT/eval.rrd)"),
    out: Path | None = typer.Option(None, help="folder for eval.json and fig4.png (default RUN_DIR)"),
    record: bool | None = typer.Option(None, "--record/--no-record",
                                       help=default("write the .rrd", "eval.record")),
    threads: int | None = threads_opt("eval"),
    params: Path = ParamsOpt,
) -> None:
    """Roll out each seed's final policy on the evaluation reference; Rerun .rrd, Fig. 4, JSON."""
    from mlddpg.evaluate.final import evaluate_run

    p = load_params(params)
    c = override(p.eval, record=record, threads=threads_for(threads, p.eval.threads))
    result = evaluate_run(run_dir, dataclasses.replace(p, eval=c), out=out, rrd=rrd, record=c.record)
    where = Path(out or run_dir)
    err.print(f"mean return {result['mean_return']:.1f} over seeds {[s['seed'] for s in result['seeds']]} "
              f"(zero action {result['zero_action_return']:.1f}); wrote {where}/eval.json, fig4.png, "
              "representation.png"
              + (f", {result['recording']}" if "recording" in result else ""))
