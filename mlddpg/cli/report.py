"""`mlddpg report`: Table II beside the paper, the paired comparison, Fig. 3 and the probe."""

from __future__ import annotations

from pathlib import Path

import typer

from mlddpg.cli.app import ParamsOpt, app, err, load_params, user_errors
from mlddpg.cli.help import default


@app.command()
@user_errors
def report(
    runs: str | None = typer.Option(None, help=default("folder of run folders (several: "
                                                       "comma-separated)", "report.runs")),
    out: Path | None = typer.Option(None, help=default("report folder", "report.out")),
    evals: Path | None = typer.Option(None, help=default("folder of `mlddpg eval` outputs; only "
                                                         "those of the reported runs are used",
                                                         "report.evals")),
    fqe: Path | None = typer.Option(None, help=default("folder of `mlddpg fqe` outputs (each "
                                                       "<run>/fqe.json; optional)", "report.fqe")),
    probe: bool | None = typer.Option(None, "--probe/--no-probe",
                                      help=default("representation probe", "report.probe")),
    final_steps: int | None = typer.Option(None, help=default("c, the final window in learning "
                                                              "steps (the paper's Appendix)",
                                                              "report.final_steps")),
    params: Path = ParamsOpt,
) -> None:
    """Table II beside the paper, paired comparison, Fig. 3, the probe: report.md + PNG + JSON."""
    from mlddpg.build.report_command import ReportRequest, make_report

    r = ReportRequest(runs, out, evals, fqe, probe, final_steps)
    metrics, where = make_report(load_params(params), r)
    for line in metrics.get("left_out", []):
        err.print(f"left out: {line}", markup=False, highlight=False)
    err.print(f"wrote {where}/report.md, metrics.json and figures")
