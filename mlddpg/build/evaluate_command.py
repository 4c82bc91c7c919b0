"""`mlddpg eval`, `mlddpg fqe` and `mlddpg view` composed: each request's defaults resolved from
the params file (validated once by config, ``requests.configured``) and handed to the
evaluation layer; the CLI prints what comes back."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

from mlddpg.build.requests import configured
from mlddpg.config.params import Params


@dataclass(frozen=True)
class EvalRequest:
    """`mlddpg eval`'s command line; None where an option was not given."""

    run_dir: Path
    rrd: Path | None = None
    out: Path | None = None
    record: bool | None = None
    threads: int | None = None


def run_eval(p: Params, r: EvalRequest) -> tuple[dict, Path]:
    """Each seed's final policy of ``r.run_dir`` on the evaluation reference (``evaluate.final``):
    its eval.json record and the folder it was written to (``--out``, else the run folder)."""
    from mlddpg.evaluate.final import evaluate_run

    c = configured(p.eval, "eval", record=r.record, threads=r.threads)
    result = evaluate_run(r.run_dir, dataclasses.replace(p, eval=c), out=r.out, rrd=r.rrd, record=c.record)
    return result, Path(r.out or r.run_dir)


@dataclass(frozen=True)
class FQERequest:
    """`mlddpg fqe`'s command line; None where an option was not given."""

    run_dir: Path
    data: Path | None = None
    out: Path | None = None
    steps: int | None = None
    truth_episodes: int | None = None
    threads: int | None = None


def run_fqe(p: Params, r: FQERequest, bar=None) -> tuple[dict, Path, str | None]:
    """Fitted Q evaluation of ``r.run_dir``'s policies (``evaluate.fqe_run``): fqe.json's record,
    the folder it was written to and the one-line warning where the fit had not converged."""
    from mlddpg.evaluate.fqe_format import unconverged
    from mlddpg.evaluate.fqe_run import fqe_run

    c = configured(p.fqe, "fqe", steps=r.steps, truth_episodes=r.truth_episodes, threads=r.threads)
    doc = fqe_run(r.run_dir, p, c, data=r.data, out=r.out, bar=bar)
    return doc, Path(r.out or r.run_dir), unconverged(doc)


def viewer(recording: Path, port: int, grpc_port: int, bind: str, host: str) -> tuple[list[str], str]:
    """The Rerun web viewer's command for ``recording`` and the address a browser on ``host``
    opens (``evaluate.recording``)."""
    from mlddpg.evaluate.recording import viewer_command, viewer_url

    return viewer_command(recording, port, grpc_port, bind), viewer_url(host, port, grpc_port)
