"""`mlddpg eval`: each seed's final policy on the evaluation reference (eval.json, Fig. 4, .rrd
and its PNG); `mlddpg fqe`: a run's policies judged from data alone (fqe.json); `mlddpg view`: a
recording in Rerun's web viewer, for a machine without a display."""

from __future__ import annotations

from pathlib import Path

import typer

from mlddpg.cli.app import ParamsOpt, app, err, load_params, threads_opt, user_errors
from mlddpg.cli.help import default
from mlddpg.common.errors import UserError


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
    from mlddpg.build.evaluate_command import EvalRequest, run_eval

    result, where = run_eval(load_params(params), EvalRequest(run_dir, rrd, out, record, threads))
    err.print(f"mean return {result['mean_return']:.1f} over seeds {[s['seed'] for s in result['seeds']]} "
              f"(zero action {result['zero_action_return']:.1f}); wrote {where}/eval.json, fig4.png, "
              "representation.png"
              + (f", {result['recording']} and {result['recording_png']}" if "recording" in result else ""))


@app.command()
@user_errors
def fqe(
    run_dir: Path = typer.Argument(..., help="run folder (policies/step-*.pt and/or policy.pt)"),
    data: Path | None = typer.Option(None, help="ERD .npz to judge on [default: the run's own data]"),
    out: Path | None = typer.Option(None, help="folder for fqe.json (default RUN_DIR)"),
    steps: int | None = typer.Option(None, help=default("regression steps", "fqe.steps")),
    truth_episodes: int | None = typer.Option(None, help=default(
        "rollouts per policy and seed for the check against the truth (0: none)", "fqe.truth_episodes")),
    threads: int | None = threads_opt("fqe"),
    params: Path = ParamsOpt,
) -> None:
    """Fitted Q evaluation: each policy's discounted value of the data's episode starts, without
    the simulator; checked against true discounted returns where the plant runs."""
    from mlddpg.build.evaluate_command import FQERequest, run_fqe
    from mlddpg.cli.progress import progress_bar

    r = FQERequest(run_dir, data, out, steps, truth_episodes, threads)
    doc, where, warning = run_fqe(load_params(params), r,
                                  bar=lambda what, total: progress_bar(what, total, "steps"))
    cmp = doc["comparison"]
    err.print(f"wrote {where}/fqe.json: discounted estimates of {len(doc['policies'])} "
              "policies"
              + ("" if cmp is None else f"; against the truth: Spearman {_num(cmp['spearman']['value'])}, "
                 f"regret@1 {_num(cmp['regret_at_1']['value'])}, mean abs error "
                 f"{_num(cmp['mean_abs_error']['value'])}"), highlight=False, soft_wrap=True)
    if warning:
        err.print(f"warning: {warning}", markup=False, highlight=False, soft_wrap=True)


def _num(x: float | None) -> str:
    return "undefined" if x is None else f"{x:.3g}"


def _free(bind: str, port: int, flag: str) -> None:
    import socket

    try:
        with socket.socket(socket.AF_INET6 if ":" in bind else socket.AF_INET) as s:
            s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as the viewer binds
            s.bind((bind, port))
    except OSError as exc:
        raise UserError(f"cannot listen on {bind}:{port} ({exc.strerror}); {flag} picks "
                        "another port (or --bind another address)") from None


@app.command()
@user_errors
def view(
    recording: Path = typer.Argument(..., help="a Rerun recording (.rrd): RUN/eval.rrd, or the "
                                     "pipeline's data/recordings/RUN.rrd"),
    port: int = typer.Option(9090, help="HTTP port of the web viewer (Rerun's default)"),
    grpc_port: int = typer.Option(9876, help="gRPC port the page reads the recording from "
                                  "(Rerun's default)"),
    bind: str = typer.Option("127.0.0.1", help="address to listen on (0.0.0.0: every interface)"),
) -> None:
    """Serve a recording in Rerun's web viewer and print its address; Ctrl-C stops it. On a
    remote machine, forward both ports: ssh -L 9090:localhost:9090 -L 9876:localhost:9876 HOST."""
    import os
    import socket
    import subprocess

    from mlddpg.build.evaluate_command import viewer

    if not recording.is_file():
        raise UserError(f"{recording}: no such recording")
    _free(bind, port, "--port")
    _free(bind, grpc_port, "--grpc-port")
    # the address a browser uses: this machine's name where it listens on every interface
    host = {"127.0.0.1": "localhost", "::1": "localhost", "0.0.0.0": socket.getfqdn(),
            "::": socket.getfqdn()}.get(bind, bind)
    command, url = viewer(recording, port, grpc_port, bind, host)
    proc = subprocess.Popen(command,
                            env=os.environ | {"RUST_LOG": "warn"}, stdin=subprocess.DEVNULL)
    reach = (f"from another machine: ssh -L {port}:localhost:{port} -L {grpc_port}:localhost:"
             f"{grpc_port} HOST, then the same address" if host == "localhost" else
             f"from any machine that reaches {host} on both ports")
    err.print(f"serving {recording}: open {url}\n  {reach}; "
              "Ctrl-C stops it", highlight=False, soft_wrap=True)
    try:
        code = proc.wait()
    except KeyboardInterrupt:  # Ctrl-C (or SIGTERM): how a server is meant to stop
        code = 0
        err.print("stopped the viewer")
    finally:
        if proc.poll() is None:
            proc.terminate()
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()
    if code != 0:
        raise UserError(f"the Rerun viewer stopped with exit code {code}")
