"""Minari datasets in and out: a local dataset becomes an ERD with all three observation types,
and an ERD becomes a Minari dataset.

Datasets are found where Minari looks (``MINARI_DATASETS_PATH``, else ``~/.minari``);
fetching one is `minari download`'s job. The observation noise of o_unrelated is drawn once,
at import, from the import's seed, so both algorithms and every prefix see the same inputs.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

import numpy as np

from mlddpg.common.errors import DataError
from mlddpg.common.schema import to_dict
from mlddpg.common.seeding import collection_streams
from mlddpg.config.observation_types import OBS_TYPES
from mlddpg.config.params import Params
from mlddpg.data.erd import ERD, array_fields, check_arrays, finish, new_meta
from mlddpg.envs.observations import Parts, RedundantObservation, StateObservation, UnrelatedObservation


def _builders(cfg, n: int, p: int) -> dict:
    return {"unrelated": UnrelatedObservation(n, 0, cfg.noise_per_dim * n),
            "redundant": RedundantObservation(n, p, 0, cfg.frames, cfg.action_frames, zero_pad=True),
            "state": StateObservation(n, 0)}


def _load(dataset_id: str):
    import minari

    try:
        return minari.load_dataset(dataset_id)
    except (FileNotFoundError, ValueError, KeyError, OSError) as exc:
        raise DataError(f"Minari dataset {dataset_id!r} not found locally ({str(exc).splitlines()[0]}); "
                        f"fetch it with `minari download {dataset_id}`") from None


def _spaces(ds, dataset_id: str) -> tuple[int, int, np.ndarray, np.ndarray]:
    import gymnasium as gym

    a, o = ds.action_space, ds.observation_space
    if not isinstance(a, gym.spaces.Box) or not np.isfinite(a.low).all() or not np.isfinite(a.high).all():
        raise DataError(f"Minari dataset {dataset_id!r}: action space {a}; mlddpg needs bounded Box actions")
    if not isinstance(o, gym.spaces.Box) or len(o.shape) != 1:
        raise DataError(f"Minari dataset {dataset_id!r}: observation space {o}; mlddpg needs a flat Box")
    return o.shape[0], a.shape[0], a.low.astype(np.float64), a.high.astype(np.float64)


def _episode_rows(ep, builders: dict, rngs: dict) -> dict[str, np.ndarray]:
    """One Minari episode as ERD rows (every observation type, o and o')."""
    obs, act = np.asarray(ep.observations, np.float64), np.asarray(ep.actions, np.float64)
    t = len(act)
    rows = {"action": act, "reward": np.asarray(ep.rewards, np.float64),
            "state": obs[:-1], "next_state": obs[1:], "step": np.arange(t, dtype=np.int32),
            "terminated": np.asarray(ep.terminations, bool), "truncated": np.asarray(ep.truncations, bool)}
    for k, b in builders.items():
        seq = [b.reset(Parts(obs[0], obs[0], np.zeros(0)), rngs[k])]
        seq += [b.step(Parts(obs[i], obs[i], np.zeros(0)), act[i - 1]) for i in range(1, t + 1)]
        seq = np.asarray(seq, np.float32)
        rows[f"obs_{k}"], rows[f"next_obs_{k}"] = seq[:-1], seq[1:]
    rows["truncated"][-1] |= not rows["terminated"][-1]
    return rows


def import_dataset(dataset_id: str, params: Params, seed: int = 0, eval_env: str | None = None) -> ERD:
    """The whole dataset as an ERD; its env (or ``eval_env``) is the ERD's plant, for evaluation."""
    ds = _load(dataset_id)
    n, p, _, _ = _spaces(ds, dataset_id)
    env = eval_env or (ds.env_spec.id if ds.env_spec is not None else None)
    cfg = params.gym.__class__(**(to_dict(params.gym) | {"id": env or f"minari:{dataset_id}"}))
    builders = {k: b for k, b in _builders(cfg, n, p).items() if k in OBS_TYPES}
    _, rngs, _ = collection_streams(seed, OBS_TYPES)  # the noise draws of a collection
    parts = []
    for i, ep in enumerate(ds.iterate_episodes()):
        rows = _episode_rows(ep, builders, rngs)
        rows["episode"] = np.full(len(rows["reward"]), i, np.int32)
        parts.append(rows)
    if not parts:
        raise DataError(f"Minari dataset {dataset_id!r} holds no episodes")
    meta = new_meta(cfg.id, to_dict(cfg), seed, {k: b.dim for k, b in builders.items()}, n, p,
                    max(len(r["reward"]) for r in parts), evaluation=env is not None,
                    source={"minari": dataset_id})
    arrays = {k: np.concatenate([r[k] for r in parts]).astype(dtype)
              for k, (dtype, _) in array_fields(meta).items()}
    check_arrays(f"Minari dataset {dataset_id!r}", arrays)
    return finish(arrays, meta, len(parts))


def _buffers(data: ERD, obs_type: str) -> list:
    from minari.data_collector import EpisodeBuffer

    o, o2 = data.obs(obs_type)
    out, a = [], data.arrays
    for e in np.unique(a["episode"]):
        idx = np.flatnonzero(a["episode"] == e)
        out.append(EpisodeBuffer(id=int(e), observations=np.concatenate((o[idx], o2[idx[-1:]])),
                                 actions=a["action"][idx], rewards=a["reward"][idx].tolist(),
                                 terminations=a["terminated"][idx].tolist(),
                                 truncations=a["truncated"][idx].tolist()))
    return out


def export_dataset(data: ERD, dataset_id: str, obs_type: str = "state", low=None, high=None) -> Path:
    """Write ``data`` seen through ``obs_type`` as Minari dataset ``dataset_id``; the folder
    appears complete or not at all (built in a temporary root, then moved)."""
    import gymnasium as gym
    import minari
    from minari.storage.datasets_root_dir import get_dataset_path

    root = get_dataset_path()
    n = data.obs(obs_type)[0].shape[1]
    act_space = gym.spaces.Box(np.asarray(low, np.float32), np.asarray(high, np.float32))
    obs_space = gym.spaces.Box(-np.inf, np.inf, (n,), np.float32)
    tmp = Path(tempfile.mkdtemp(prefix=".mlddpg-export-", dir=root))
    old = os.environ.get("MINARI_DATASETS_PATH")
    try:
        os.environ["MINARI_DATASETS_PATH"] = str(tmp)
        minari.create_dataset_from_buffers(dataset_id, _buffers(data, obs_type), env=None,
                                           action_space=act_space, observation_space=obs_space,
                                           algorithm_name="mlddpg ERD (OU exploration)",
                                           data_format="hdf5")
        built = get_dataset_path(dataset_id)
        final = root / built.relative_to(tmp)
        if final.exists():
            raise DataError(f"Minari dataset {dataset_id!r} exists already at {final}")
        final.parent.mkdir(parents=True, exist_ok=True)
        os.replace(built, final)
        return final
    finally:
        if old is None:
            os.environ.pop("MINARI_DATASETS_PATH", None)
        else:
            os.environ["MINARI_DATASETS_PATH"] = old
        shutil.rmtree(tmp, ignore_errors=True)


def export_erd(data: ERD, dataset_id: str, obs_type: str, p: Params) -> Path:
    """`mlddpg export`: ``data`` as Minari dataset ``dataset_id``, its action space the plant's
    actuator range where the ERD names an env (its data's range otherwise)."""
    from mlddpg.envs.make import make_task, with_plant

    env, dim = data.meta["env"], data.meta["action_dim"]
    task = make_task(env, with_plant(p, env, data.meta["env_params"]), "train") \
        if data.meta.get("evaluation", True) else None
    low = task.action_low if task is not None else data.arrays["action"].min(0)
    high = task.action_high if task is not None else data.arrays["action"].max(0)
    return export_dataset(data, dataset_id, obs_type, np.broadcast_to(low, (dim,)),
                          np.broadcast_to(high, (dim,)))
