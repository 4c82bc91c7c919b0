"""A training run's identity (what it learns from) and its run.json, stored once.

``RunSpec`` holds the selections and paths of one run; the hyperparameters live in the stage
configs (``TrainConfig``, ``NetworkConfig``), the plant in the ERD it learns from. run.json,
checkpoint.pt and policy.pt each record every value once, under these keys.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path

from mlddpg.common.atomic import write_text
from mlddpg.common.errors import DataError
from mlddpg.runs import layout

RUN_FORMAT, RUN_VERSION = "mlddpg-run", 2


@dataclass(frozen=True)
class RunSpec:
    """What one training run learns from: plant, algorithm, observations, data and seeds."""

    env: str
    algo: str
    obs_type: str
    seeds: tuple[int, ...]
    data: str
    size: int
    model: str | None = None
    objective: str | None = None  # layer 1's pre-training objective (pretrained layers only)

    def as_dict(self) -> dict:
        return asdict(self) | {"seeds": list(self.seeds)}

    @classmethod
    def from_dict(cls, d: dict) -> RunSpec:
        return cls(d["env"], d["algo"], d["obs_type"], tuple(d["seeds"]), d["data"], int(d["size"]),
                   d.get("model"), d.get("objective"))


TIMING = layout.TIMING  # a run folder's measurements of its last session (.dvcignore'd)


def write_timing(path: Path, record: dict) -> None:
    """What the last session of a run measured (wall seconds, where its evaluations ran):
    kept out of run.json, which must be the same bits for the same seed, and out of DVC's
    hashes (``.dvcignore``)."""
    write_text(path, json.dumps(record, indent=2) + "\n")


def write_run_json(path: Path, record: dict) -> None:
    write_text(path, json.dumps({"format": RUN_FORMAT, "version": RUN_VERSION} | record,
                                indent=2) + "\n")


def read_run_json(path: Path, keys=("env", "algo", "obs_type", "size", "seeds", "data")) -> dict:
    """A run.json (this version's, or version 1's flat layout, which has the same keys)."""
    try:
        obj = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise DataError(f"{path}: unreadable JSON ({exc})") from None
    missing = [k for k in keys if not isinstance(obj, dict) or k not in obj]
    if missing:
        raise DataError(f"{path}: missing {', '.join(missing)}")
    version = obj.get("version", 1)
    if version not in (1, RUN_VERSION):
        raise DataError(f"{path}: run.json format version {version!r}; this mlddpg reads 1 and "
                        f"{RUN_VERSION}")
    return obj
