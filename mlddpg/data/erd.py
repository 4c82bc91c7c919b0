"""The Experience Replay Database (the paper's Sec. IV): its file format, load, validate, prefix.

One collection serves every experiment of a seed: each transition stores both observation
types (o and o'), the action, the reward, the internal states s and s', and the episode
boundaries. Smaller ERDs are prefixes of a larger one with the same seed, so all sizes are
nested and paired.
"""

from __future__ import annotations

import json
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mlddpg.common.atomic import atomic_open
from mlddpg.common.errors import DataError
from mlddpg.config.observation_types import OBS_TYPES, check

FORMAT, VERSION = "mlddpg-erd", 1


def array_fields(meta: dict) -> dict[str, tuple[type, tuple[int, ...]]]:
    """Array name -> (dtype, trailing shape) for an ERD with this metadata."""
    s, p, dims = meta["state_dim"], meta["action_dim"], meta["obs_dims"]
    out: dict[str, tuple[type, tuple[int, ...]]] = {}
    for obs in OBS_TYPES:
        out[f"obs_{obs}"] = out[f"next_obs_{obs}"] = (np.float32, (dims[obs],))
    out |= {"action": (np.float64, (p,)), "reward": (np.float64, ()),
            "state": (np.float64, (s,)), "next_state": (np.float64, (s,)),
            "episode": (np.int32, ()), "step": (np.int32, ()),
            "terminated": (np.bool_, ()), "truncated": (np.bool_, ())}
    return out


def new_meta(env: str, env_params: dict, seed: int, obs_dims: dict, state_dim: int,
             action_dim: int, episode_steps: int, **extra) -> dict:
    """The metadata every ERD writer starts from (``finish`` adds size, episodes, statistics)."""
    import mlddpg

    return {"format": FORMAT, "version": VERSION, "env": env, "env_params": env_params,
            "seed": seed, "mlddpg_version": mlddpg.__version__, "obs_dims": obs_dims,
            "state_dim": state_dim, "action_dim": action_dim, "episode_steps": episode_steps,
            **extra}


def finish(arrays: dict[str, np.ndarray], meta: dict, episodes: int) -> ERD:
    """The ERD of filled ``arrays``: its size, episode count and action statistics recorded."""
    mean, std = action_stats(arrays["action"])
    return ERD(arrays, meta | {"size": len(arrays["reward"]), "episodes": episodes,
                               "action_mean": mean, "action_std": std})


def action_stats(action: np.ndarray) -> tuple[list[float], list[float]]:
    std = action.std(axis=0)
    return action.mean(axis=0).tolist(), np.where(std > 0, std, 1.0).tolist()


@dataclass(frozen=True)
class ERD:
    """Arrays of one ERD (rows = transitions) and its metadata."""

    arrays: dict[str, np.ndarray]
    meta: dict

    @property
    def size(self) -> int:
        return len(self.arrays["reward"])

    def obs(self, obs_type: str) -> tuple[np.ndarray, np.ndarray]:
        """(o, o') for one observation type; "state" gives the internal states (s, s')."""
        if obs_type == "state":
            return self.arrays["state"], self.arrays["next_state"]
        check(obs_type, "obs")
        return self.arrays[f"obs_{obs_type}"], self.arrays[f"next_obs_{obs_type}"]

    @property
    def action_mean(self) -> np.ndarray:
        return np.asarray(self.meta["action_mean"])

    @property
    def action_std(self) -> np.ndarray:
        return np.asarray(self.meta["action_std"])

    def prefix(self, n: int) -> ERD:
        """The first n transitions; action statistics are recomputed on them."""
        if not 0 < n <= self.size:
            raise DataError(f"ERD prefix {n} out of range: the ERD holds {self.size} transitions")
        arrays = {k: v[:n] for k, v in self.arrays.items()}
        mean, std = action_stats(arrays["action"])
        meta = self.meta | {"size": n, "prefix_of": self.size, "action_mean": mean,
                            "action_std": std}
        return ERD(arrays, meta)

    def held_out(self, size: int, samples: int) -> tuple[bool, slice]:
        """The rows that judge what was learned on the first ``size`` transitions, the one
        definition of "held out" (pre-training's held-out loss, the probe): the first
        ``samples`` transitions of the episodes that start after the prefix (none of the
        prefix's episodes, so no row shares an episode with training); the prefix's last
        ``samples`` when the ERD holds no later episode (then ``False``)."""
        ep = self.arrays["episode"]
        later = np.flatnonzero(ep[size:] > ep[size - 1]) + size if size < self.size else []
        if len(later):
            first = int(later[0])
            return True, slice(first, min(self.size, first + samples))
        end = min(size, self.size)
        return False, slice(max(0, end - samples), end)


def save(erd: ERD, path: str | Path) -> None:
    """Write the ERD as an uncompressed .npz (byte-deterministic) atomically; data that are not
    finite are refused before anything is written (``check_finite``)."""
    check_arrays(path, erd.arrays)
    with atomic_open(path) as f:
        np.savez(f, meta=np.array(json.dumps(erd.meta, sort_keys=True)), **erd.arrays)


def check_finite(where, name: str, x: np.ndarray) -> None:
    """One DataError line naming the first non-finite value of array ``name``: its field and
    row (a transition), e.g. "reward row 17 is nan"."""
    if x.dtype.kind != "f":
        return
    bad = ~np.isfinite(x)
    if bad.any():
        first = np.argwhere(bad)[0]
        col = f", column {', '.join(map(str, first[1:]))}" if len(first) > 1 else ""
        raise DataError(f"{where}: {name} row {first[0]}{col} is {x[tuple(first)]} (the data "
                        "must be finite)")


def check_arrays(where, arrays: dict[str, np.ndarray]) -> None:
    """Every float array of an ERD-to-be finite (``check_finite``), in field order."""
    for name, x in arrays.items():
        check_finite(where, name, np.asarray(x))


def _check(path: Path, arrays: dict[str, np.ndarray], meta: dict) -> None:
    if meta.get("format") != FORMAT:
        raise DataError(f"{path}: not an mlddpg ERD (format {meta.get('format')!r})")
    if meta.get("version") != VERSION:
        raise DataError(f"{path}: ERD format version {meta.get('version')!r}, expected {VERSION}")
    try:
        fields = array_fields(meta)
        n = int(meta["size"])
    except (KeyError, TypeError, ValueError) as exc:
        raise DataError(f"{path}: ERD metadata lacks {exc}") from None
    for name, (dtype, shape) in fields.items():
        if name not in arrays:
            raise DataError(f"{path}: ERD lacks array {name!r}")
        x = arrays[name]
        if x.dtype != dtype:
            raise DataError(f"{path}: array {name!r} has dtype {x.dtype}, expected "
                            f"{np.dtype(dtype)}")
        if x.shape != (n, *shape):
            raise DataError(f"{path}: array {name!r} has shape {x.shape}, expected {(n, *shape)}")
        check_finite(path, name, x)
    mean, std = action_stats(arrays["action"])
    if not (np.allclose(mean, meta["action_mean"]) and np.allclose(std, meta["action_std"])):
        raise DataError(f"{path}: action statistics in the metadata do not match the actions")


def load(path: str | Path) -> ERD:
    """Load and validate an ERD; any problem is one ``DataError`` line naming the file."""
    p = Path(path)
    if not p.is_file():
        raise DataError(f"{p}: ERD file not found")
    try:
        with np.load(p, allow_pickle=False) as z:
            if "meta" not in z.files:
                raise DataError(f"{p}: not an mlddpg ERD (no metadata)")
            meta = json.loads(str(z["meta"]))
            arrays = {k: z[k] for k in z.files if k != "meta"}
    except DataError:
        raise
    except (zipfile.BadZipFile, ValueError, OSError, EOFError, json.JSONDecodeError) as exc:
        raise DataError(f"{p}: unreadable ERD (truncated or not an .npz): "
                        f"{str(exc).splitlines()[0] if str(exc) else type(exc).__name__}") from None
    if not isinstance(meta, dict):
        raise DataError(f"{p}: not an mlddpg ERD (metadata is not a mapping)")
    _check(p, arrays, meta)
    return ERD(arrays, meta)
