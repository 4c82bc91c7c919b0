"""A command's inputs: an ERD prefix, and how to make a missing ERD or model file."""

from __future__ import annotations

from pathlib import Path

from mlddpg.common.errors import DataError
from mlddpg.config.params import Params
from mlddpg.config.plants import PLANTS
from mlddpg.data import erd


def collect_hint(path: Path, env: str, seed: int | None = None) -> str:
    """How to make a missing ERD: the matching `mlddpg collect` (its env read off a file named
    like the pipeline's, ENV-sSEED.npz, else ``env``), or the DVC stage."""
    stem = path.stem.rpartition("-s")[0]
    env = stem if stem in PLANTS else env
    s = "" if seed is None else f" --seed {seed}"
    return (f"make it with `mlddpg collect --env {env}{s} --out {path}` "
            f"(or `dvc repro` for the pipeline's files)")


def pretrain_hint(model: Path, data: Path, obs: str, size: int, seeds: str,
                  objective: str | None = None) -> str:
    """The `mlddpg pretrain` that makes a missing model file (with its objective where it is
    not the paper's, so the model is what `train` asked for)."""
    named = "" if objective in (None, "predictive") else f" --objective {objective}"
    return (f"make it with `mlddpg pretrain --data {data} --obs {obs} --size {size} "
            f"--seeds {seeds}{named} --out {model}` (or `dvc repro` for the pipeline's files)")


def load_prefix(data: Path, size: int | None, p: Params | None = None) -> erd.ERD:
    """The ERD's first ``size`` transitions (all with None); a missing file says how to make it."""
    if not data.is_file() and p is not None:
        raise DataError(f"{data}: ERD file not found; {collect_hint(data, p.collect.env)}")
    whole = erd.load(data)
    return whole if size is None else whole.prefix(size)
