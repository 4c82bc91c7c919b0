"""Minari datasets in and out: a local dataset becomes an ERD with all three observation types,
and an ERD becomes a Minari dataset that comes back as the same ERD.

Datasets are found where Minari looks (``MINARI_DATASETS_PATH``, else ``~/.minari``);
fetching one is `minari download`'s job. The observation noise of o_unrelated is drawn once,
at import, from the import's seed, so both algorithms and every prefix see the same inputs.

An export records what a re-import needs: the env spec of the plant's registered Gymnasium id
(or of the Gymnasium id the ERD came from) with the plant's constants, the ERD's own metadata
(``RECORD`` in the dataset's metadata.json) and, in each episode's infos, every observation
type and the internal states. Such a dataset imports back as the ERD it was and evaluates
on its plant without ``--eval-env``.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import warnings
from pathlib import Path

import numpy as np

from mlddpg.common.errors import DataError, UserError
from mlddpg.common.schema import to_dict
from mlddpg.common.seeding import collection_streams
from mlddpg.config.observation_types import OBS_TYPES
from mlddpg.config.params import Params
from mlddpg.data.erd import ERD, FORMAT, VERSION, array_fields, check_arrays, finish, new_meta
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


def _step_rows(ep, i: int) -> dict[str, np.ndarray]:
    """Episode ``i``'s actions, rewards, ends and step indices as ERD rows."""
    act = np.asarray(ep.actions, np.float64)
    t = len(act)
    return {"action": act, "reward": np.asarray(ep.rewards, np.float64),
            "terminated": np.asarray(ep.terminations, bool), "truncated": np.asarray(ep.truncations, bool),
            "step": np.arange(t, dtype=np.int32), "episode": np.full(t, i, np.int32)}


def _episode_rows(ep, i: int, builders: dict, rngs: dict) -> dict[str, np.ndarray]:
    """A foreign Minari episode as ERD rows (every observation type, o and o', built here)."""
    rows = _step_rows(ep, i)
    obs, act, t = np.asarray(ep.observations, np.float64), rows["action"], len(rows["action"])
    rows |= {"state": obs[:-1], "next_state": obs[1:]}
    for k, b in builders.items():
        seq = [b.reset(Parts(obs[0], obs[0], np.zeros(0)), rngs[k])]
        seq += [b.step(Parts(obs[j], obs[j], np.zeros(0)), act[j - 1]) for j in range(1, t + 1)]
        seq = np.asarray(seq, np.float32)
        rows[f"obs_{k}"], rows[f"next_obs_{k}"] = seq[:-1], seq[1:]
    rows["truncated"][-1] |= not rows["terminated"][-1]
    return rows


def check_id(dataset_id: str) -> str:
    """Minari's rule for a dataset id, (namespace/)name-vN, checked before anything is written."""
    from minari.dataset.minari_dataset import parse_dataset_id

    try:
        version = parse_dataset_id(dataset_id)[2]
    except (TypeError, ValueError):
        version = None
    if version is None:
        raise UserError(f"Minari dataset id {dataset_id!r}: Minari needs (namespace/)name-vN, "
                        f"for example me/{dataset_id.rsplit('/', 1)[-1] or 'data'}-v0")
    return dataset_id


def import_dataset(dataset_id: str, params: Params, seed: int = 0, eval_env: str | None = None) -> ERD:
    """The whole dataset as an ERD. A dataset that ``export_erd`` wrote comes back as the ERD it
    was (its plant, constants and every observation type); any other gets its env (or
    ``eval_env``) as the ERD's plant, for evaluation, and observations built here."""
    ds = _load(dataset_id)
    record = ds.storage.metadata.get(RECORD)
    if record is not None:
        return _import_own(ds, dataset_id, record, eval_env)
    n, p, _, _ = _spaces(ds, dataset_id)
    env = eval_env or (ds.env_spec.id if ds.env_spec is not None else None)
    cfg = params.gym.__class__(**(to_dict(params.gym) | {"id": env or f"minari:{dataset_id}"}))
    builders = {k: b for k, b in _builders(cfg, n, p).items() if k in OBS_TYPES}
    _, rngs, _ = collection_streams(seed, OBS_TYPES)  # the noise draws of a collection
    parts = [_episode_rows(ep, i, builders, rngs) for i, ep in enumerate(ds.iterate_episodes())]
    meta = new_meta(cfg.id, to_dict(cfg), seed, {k: b.dim for k, b in builders.items()}, n, p,
                    max((len(r["reward"]) for r in parts), default=0), evaluation=env is not None,
                    source={"minari": dataset_id})
    return _assemble(dataset_id, parts, meta)


def _assemble(dataset_id: str, parts: list[dict], meta: dict) -> ERD:
    if not parts:
        raise DataError(f"Minari dataset {dataset_id!r} holds no episodes")
    arrays = {k: np.concatenate([r[k] for r in parts]).astype(dtype)
              for k, (dtype, _) in array_fields(meta).items()}
    check_arrays(f"Minari dataset {dataset_id!r}", arrays)
    return finish(arrays, meta, len(parts))


# Per-step arrays an export keeps in each episode's infos (T + 1 rows: o_0 .. o_T), so that a
# re-import gets the ERD's own observations, noise draws included, and its internal states.
CARRIED = tuple(f"obs_{k}" for k in OBS_TYPES) + ("state",)
RECORD = "mlddpg_erd"  # the key of the ERD's metadata in the dataset's metadata.json
FINISHED = ("size", "episodes", "action_mean", "action_std", "source")  # ``finish`` recomputes


def _checked_record(dataset_id: str, record: dict, eval_env: str | None) -> dict:
    """The ERD metadata an export recorded, of this ERD format version; ``eval_env`` names an
    env only for an ERD that names none (one imported from a dataset without an env)."""
    if (record.get("format"), record.get("version")) != (FORMAT, VERSION):
        raise DataError(f"Minari dataset {dataset_id!r}: its {RECORD!r} record is "
                        f"{record.get('format')!r} version {record.get('version')!r}; this mlddpg "
                        f"reads {FORMAT!r} version {VERSION}")
    if eval_env is None:
        return record
    if record.get("evaluation", True):
        if eval_env != record["env"]:
            raise UserError(f"Minari dataset {dataset_id!r} holds an ERD of {record['env']} (its "
                            f"record says so); --eval-env {eval_env} does not apply")
        return record
    constants = record["env_params"] | ({"id": eval_env} if "id" in record["env_params"] else {})
    return record | {"env": eval_env, "env_params": constants, "evaluation": True}


def _import_own(ds, dataset_id: str, record: dict, eval_env: str | None) -> ERD:
    """The ERD ``export_erd`` wrote, every ``CARRIED`` array from the episodes' infos."""
    record = _checked_record(dataset_id, record, eval_env)
    parts = []
    for i, ep in enumerate(ds.iterate_episodes()):
        rows = _step_rows(ep, i)
        missing = [key for key in CARRIED if key not in (ep.infos or {})]
        if missing:
            raise DataError(f"Minari dataset {dataset_id!r}: episode {i}'s infos lack {missing}, "
                            "which its mlddpg export wrote")
        for key in CARRIED:
            seq = np.asarray(ep.infos[key])
            rows[key], rows[f"next_{key}"] = seq[:-1], seq[1:]
        parts.append(rows)
    meta = {k: v for k, v in record.items() if k not in FINISHED} | {"source": {"minari": dataset_id}}
    return _assemble(dataset_id, parts, meta)


def _sequence(o: np.ndarray, o2: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """One episode's o_0 .. o_T from its rows of (o, o')."""
    return np.concatenate((o[idx], o2[idx[-1:]]))


def _buffers(data: ERD, obs_type: str) -> list:
    from minari.data_collector import EpisodeBuffer

    a = data.arrays
    out = []
    for e in np.unique(a["episode"]):
        idx = np.flatnonzero(a["episode"] == e)
        infos = {key: _sequence(a[key], a[f"next_{key}"], idx) for key in CARRIED}
        out.append(EpisodeBuffer(id=int(e), observations=_sequence(*data.obs(obs_type), idx),
                                 actions=a["action"][idx], rewards=a["reward"][idx].tolist(),
                                 terminations=a["terminated"][idx].tolist(),
                                 truncations=a["truncated"][idx].tolist(), infos=infos))
    return out


def _env_specs(meta: dict, obs_type: str):
    """(env spec, evaluation env spec) of the plant or Gymnasium env the ERD came from, or
    (None, None) where it names none. A plant's spec carries its constants, so Minari's
    ``recover_environment()`` builds the same plant."""
    import dataclasses

    import gymnasium as gym

    import mlddpg.envs  # noqa: F401 (registers the plants' Gymnasium ids)
    from mlddpg.config.plants import PLANTS, plant

    name = meta["env"]
    if not meta.get("evaluation", True):
        return None, None
    try:
        spec = gym.spec(plant(name).gym_id)
    except gym.error.Error:
        return None, None
    if name not in PLANTS:
        return spec, spec
    kw = {"obs_type": obs_type, "params": meta["env_params"]}
    return tuple(dataclasses.replace(spec, kwargs=kw | {"reference": r}) for r in ("train", "eval"))


def _describe(data: ERD, obs_type: str) -> str:
    m = data.meta
    return (f"An mlddpg ERD of {m['env']}: {data.size} transitions in {m['episodes']} episodes "
            f"(seed {m['seed']}), observations o_{obs_type}; every episode's infos hold "
            f"{', '.join(CARRIED)}, and metadata key {RECORD!r} the ERD's record.")


def export_dataset(data: ERD, dataset_id: str, obs_type: str = "state", low=None, high=None,
                   author: str | None = None, author_email: str | None = None) -> Path:
    """Write ``data`` seen through ``obs_type`` as Minari dataset ``dataset_id``; the folder
    appears complete or not at all (built in a temporary root, then moved)."""
    import gymnasium as gym
    import minari
    from minari.storage.datasets_root_dir import get_dataset_path

    check_id(dataset_id)
    root = get_dataset_path()
    n = data.obs(obs_type)[0].shape[1]
    env, eval_env = _env_specs(data.meta, obs_type)
    tmp = Path(tempfile.mkdtemp(prefix=".mlddpg-export-", dir=root))
    old = os.environ.get("MINARI_DATASETS_PATH")
    try:
        os.environ["MINARI_DATASETS_PATH"] = str(tmp)
        with warnings.catch_warnings():  # Minari's advice on the fields left empty on purpose
            warnings.filterwarnings("ignore", category=UserWarning, module=r"minari\.")
            ds = minari.create_dataset_from_buffers(
                dataset_id, _buffers(data, obs_type), env=env, eval_env=eval_env,
                action_space=gym.spaces.Box(np.asarray(low, np.float32), np.asarray(high, np.float32)),
                observation_space=gym.spaces.Box(-np.inf, np.inf, (n,), np.float32),
                algorithm_name="mlddpg ERD (OU exploration)", author=author, author_email=author_email,
                description=_describe(data, obs_type), data_format="hdf5")
        ds.storage.update_metadata({RECORD: data.meta})
        return _move(tmp, root, dataset_id)
    finally:
        if old is None:
            os.environ.pop("MINARI_DATASETS_PATH", None)
        else:
            os.environ["MINARI_DATASETS_PATH"] = old
        shutil.rmtree(tmp, ignore_errors=True)


def _move(tmp: Path, root: Path, dataset_id: str) -> Path:
    from minari.storage.datasets_root_dir import get_dataset_path

    built = get_dataset_path(dataset_id)
    final = root / built.relative_to(tmp)
    if final.exists():
        raise DataError(f"Minari dataset {dataset_id!r} exists already at {final}")
    final.parent.mkdir(parents=True, exist_ok=True)
    os.replace(built, final)
    return final


def export_erd(data: ERD, dataset_id: str, obs_type: str, p: Params, author: str | None = None,
               author_email: str | None = None) -> Path:
    """`mlddpg export`: ``data`` as Minari dataset ``dataset_id``, its action space the plant's
    actuator range where the ERD names an env (its data's range otherwise)."""
    from mlddpg.envs.make import make_task, with_plant

    env, dim = data.meta["env"], data.meta["action_dim"]
    task = make_task(env, with_plant(p, env, data.meta["env_params"]), "train") \
        if data.meta.get("evaluation", True) else None
    low = task.action_low if task is not None else data.arrays["action"].min(0)
    high = task.action_high if task is not None else data.arrays["action"].max(0)
    return export_dataset(data, dataset_id, obs_type, np.broadcast_to(low, (dim,)),
                          np.broadcast_to(high, (dim,)), author, author_email)
