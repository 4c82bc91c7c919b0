"""What `--help` says about each option's default, and how a missing input is made.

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


def collect_hint(path: Path, env: str, seed: int | None = None) -> str:
    """How to make a missing ERD: the matching `mlddpg collect` (its env read off a file named
    like the pipeline's, ENV-sSEED.npz, else ``env``), or the DVC stage."""
    from mlddpg.config.plants import PLANTS

    stem = path.stem.rpartition("-s")[0]
    env = stem if stem in PLANTS else env
    s = "" if seed is None else f" --seed {seed}"
    return (f"make it with `mlddpg collect --env {env}{s} --out {path}` "
            f"(or `dvc repro` for the pipeline's files)")


def pretrain_hint(model: Path, data: Path, obs: str, size: int, seeds: str) -> str:
    return (f"make it with `mlddpg pretrain --data {data} --obs {obs} --size {size} "
            f"--seeds {seeds} --out {model}` (or `dvc repro` for the pipeline's files)")
