"""`mlddpg report` composed: the request's defaults resolved from the params file's `report`
section (validated once by config, ``requests.configured``) and the report built from them."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from mlddpg.build.requests import configured
from mlddpg.config.params import Params


@dataclass(frozen=True)
class ReportRequest:
    """`mlddpg report`'s command line; None where an option was not given."""

    runs: str | None = None
    out: Path | None = None
    evals: Path | None = None
    fqe: Path | None = None
    probe: bool | None = None
    final_steps: int | None = None


def make_report(p: Params, r: ReportRequest) -> tuple[dict, str]:
    """report.md, metrics.json and the figures of the runs ``r`` names (``report.document``): the
    metrics and the report folder."""
    from mlddpg.report.document import build_report

    text = lambda v: None if v is None else str(v)  # noqa: E731
    c = configured(p.report, "report", runs=r.runs, out=text(r.out), evals=text(r.evals),
                   fqe=text(r.fqe), probe=r.probe, final_steps=r.final_steps)
    return build_report(c.runs, c.out, p, c, probe=c.probe), c.out
