"""The typer app every command registers with, and what all commands share: the params file,
option overrides, one-line errors with their exit codes.

typer and rich are used only in ``mlddpg.cli``. Every option defaults from params.yaml
(``--params`` picks another file); bad input is one line on stderr and exit code 2.
"""

from __future__ import annotations

import functools
import os
import signal
from pathlib import Path

import typer
from rich.console import Console
from rich.text import Text
from typer import rich_utils

from mlddpg.cli.help import default
from mlddpg.common.errors import Interrupted, SimulationError, TrainingDiverged, UserError, WriteFailed
from mlddpg.common.interrupts import handling


def _folding_help_text(make):
    """typer's help-text builder with long words folded onto the next line instead of cut with
    an ellipsis, so a default path shows whole at 80 columns (typer 0.29's rich help renders
    each option's help in a table cell that cuts a word longer than the cell)."""
    @functools.wraps(make)
    def build(**kwargs):
        text = make(**kwargs)
        if isinstance(text, Text):
            text.overflow = "fold"
        return text
    return build


rich_utils._make_rich_text = _folding_help_text(rich_utils._make_rich_text)

app = typer.Typer(no_args_is_help=True, add_completion=False,
                  help="ML-DDPG (Munk, Kober, Babuska, CDC 2016) and DDPG on a fixed ERD.")
err = Console(stderr=True)


@app.callback()
def _root() -> None:
    """ML-DDPG (Munk, Kober, Babuska, CDC 2016) and DDPG on a fixed ERD."""


ParamsOpt = typer.Option(Path("params.yaml"), "--params",
                         help="params file: the source of every default shown here")


class Terminated(KeyboardInterrupt):
    """SIGTERM outside a training loop: stop as Ctrl-C does (temporary files removed)."""


def _terminate(signum, frame) -> None:
    raise Terminated


def _stopped(exc: BaseException) -> typer.Exit:
    """Ctrl-C exits 130, SIGTERM 143 (128 + the signal), each with one line."""
    if isinstance(exc, Interrupted):
        code, what = 128 + exc.signum, str(exc)
    else:
        code, what = (143 if isinstance(exc, Terminated) else 130), "no file was left half-written"
    err.print(f"[bold red]interrupted[/]: {what}", highlight=False)
    return typer.Exit(code)


def user_errors(fn):
    """Our errors as one line on stderr: a UserError exits 2, a failure of ours 1, Ctrl-C 130,
    SIGTERM 143. ``MLDDPG_DEBUG=1`` re-raises instead, with the traceback."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            with handling((signal.SIGTERM,), _terminate):
                return fn(*args, **kwargs)
        except typer.Exit:
            raise
        except (UserError, SimulationError, TrainingDiverged, WriteFailed, KeyboardInterrupt,
                Interrupted) as exc:
            if os.environ.get("MLDDPG_DEBUG") == "1":
                raise
            if isinstance(exc, (KeyboardInterrupt, Interrupted)):
                raise _stopped(exc) from None
            head = "error" if isinstance(exc, UserError) else type(exc).__name__
            err.print(f"[bold red]{head}:[/] {exc}", highlight=False, soft_wrap=True)
            raise typer.Exit(2 if isinstance(exc, UserError) else 1) from None
        except Exception as exc:  # a bug of ours: one line, the traceback on request
            if os.environ.get("MLDDPG_DEBUG") == "1":
                raise
            first = str(exc).splitlines()[0] if str(exc) else ""
            err.print(f"[bold red]internal error:[/] {type(exc).__name__}: {first} "
                      "(MLDDPG_DEBUG=1 shows the traceback)", highlight=False, soft_wrap=True)
            raise typer.Exit(1) from None

    return wrapper


def load_params(path: Path):
    """The params file of ``--params`` (./params.yaml if there is one, else the built-in values)."""
    from mlddpg.config.params import load_params as load

    explicit = path != Path("params.yaml")
    return load(path if (explicit or path.exists()) else None)


def override(cfg, command: str, **cli):
    """The config section with every option given on ``command``'s line on top, validated by
    config once (``build.requests.configured``: the error names the option)."""
    from mlddpg.build.requests import configured

    return configured(cfg, command, **cli)


def obs_opt(section: str):
    return typer.Option(None, help=default("observation type: unrelated | redundant | state "
                                           "(a control)", f"{section}.obs"))


def seeds_opt(section: str):
    return typer.Option(None, help=default("seeds, e.g. 0-4 or 0,3,7 (a batch dimension)",
                                           f"{section}.seeds"))


def threads_opt(section: str, automatic: bool = False):
    what = "torch threads" + (" (0: the one-thread rule of common/threads.py)" if automatic else "")
    return typer.Option(None, help=default(what, f"{section}.threads"))


def checked_obs(obs: str | None) -> str | None:
    from mlddpg.config.observation_types import check

    return None if obs is None else check(obs, "--obs")


def checked_objective(name: str | None) -> str | None:
    from mlddpg.config.algorithms import OBJECTIVE_NAMES

    if name is not None and name not in OBJECTIVE_NAMES:
        raise UserError(f"unknown --objective {name!r}; choose one of {', '.join(OBJECTIVE_NAMES)}")
    return name
