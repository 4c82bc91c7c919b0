"""What `--help` says about each option's default (how a missing input is made: ``build.inputs``).

The defaults come from the params file in effect: the one ``--params`` names on the command
line, else ``./params.yaml`` when there is one, else the built-in paper values; `--help` says
which.
"""

from __future__ import annotations

import sys
from functools import cache
from pathlib import Path

from mlddpg.common.errors import UserError
from mlddpg.config.params import DEFAULT_PARAMS, Params, load_params


def _params_argument(argv: list[str]) -> Path | None:
    """The file of a ``--params FILE`` / ``--params=FILE`` on the command line (help texts are
    built before typer parses it)."""
    for i, arg in enumerate(argv):
        if arg == "--params" and i + 1 < len(argv):
            return Path(argv[i + 1])
        if arg.startswith("--params="):
            return Path(arg.split("=", 1)[1])
    return None


@cache
def _defaults() -> tuple[Params | None, str]:
    path = _params_argument(sys.argv[1:]) or DEFAULT_PARAMS
    if not path.exists():
        if path != DEFAULT_PARAMS:
            return None, f"{path} does not exist"
        return Params(), "built-in paper value; no ./params.yaml"
    try:
        return load_params(path), f"from {path if path != DEFAULT_PARAMS else './params.yaml'}"
    except UserError:
        return None, f"{path} is invalid"


def default(text: str, dotted: str) -> str:
    """``text`` plus where its default comes from, e.g. "(default 30000, from ./params.yaml)"."""
    params, source = _defaults()
    if params is None:
        return f"{text} (default: {source})"
    value = params
    for part in dotted.split("."):
        value = getattr(value, part)
    return f"{text} (default {value}, {source})"
