"""`mlddpg train`'s request and every decision its command line leaves open: the settings
(params with the options on top, validated once by config: ``requests.configured``), the run
(offline on an ERD prefix, ``--online`` or ``--replay``, with the objective's default) and its
folder."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from mlddpg.build.requests import configured
from mlddpg.common.errors import UserError
from mlddpg.config.params import Params, TrainConfig, TrainDefaults


@dataclass(frozen=True)
class TrainRequest:
    """`mlddpg train`'s command line; None where an option was not given."""

    algo: str | None = None
    learner: str | None = None
    obs: str | None = None
    data: Path | None = None
    size: int | None = None
    model: Path | None = None
    seeds: str | None = None
    steps: int | None = None
    eval_interval: int | None = None
    tau: float | None = None
    checkpoint_interval: int | None = None
    snapshot_interval: int | None = None
    objective: str | None = None
    layer1_mode: str | None = None
    out: Path | None = None
    online: bool = False
    env: str | None = None
    warmup: int | None = None
    replay: Path | None = None
    threads: int | None = None
    plant_mismatch_ok: bool = False
    members: Path | None = None    # --members FILE: a batch of members (build.members_run)


def train_settings(p: Params, r: TrainRequest) -> tuple[TrainDefaults, TrainConfig]:
    """The run's selections and train settings: params with the request's values on top."""
    d = configured(p.train_defaults, "train", algo=r.algo, obs=r.obs, size=r.size, seeds=r.seeds)
    c = configured(p.train, "train", steps=r.steps, eval_interval=r.eval_interval,
                   checkpoint_interval=r.checkpoint_interval, tau=r.tau, learner=r.learner,
                   snapshot_interval=r.snapshot_interval, layer1_mode=r.layer1_mode, threads=r.threads)
    return d, c


def train_built(p: Params, d: TrainDefaults, c: TrainConfig, r: TrainRequest):
    """The run `mlddpg train` trains: offline on an ERD prefix, ``--online``, or ``--replay``
    of an online run's data. The objective: ``--objective``; else, offline, the one an explicit
    ``--model`` records (``offline_run``); else ``pretrain.objective``."""
    from mlddpg.build import offline_run, online_run
    from mlddpg.build.inputs import load_prefix

    if r.replay is not None:
        if r.online or any(v is not None for v in (r.data, r.model, r.size, r.env, r.warmup)):
            raise UserError("--replay learns from an online run's data: no --online, --data, "
                            "--model, --size, --env, --warmup")
        return online_run.replay_from(p, d, c, r.replay, r.seeds, r.obs, r.steps,
                                      r.objective or p.pretrain.objective)
    if r.online:
        return online_run.online_from(p, d, c, r.env, r.data, r.warmup,
                                      r.objective or p.pretrain.objective)
    data = Path(r.data or d.data)
    return offline_run.offline_run(p, d, c, load_prefix(data, d.size, p), data, r.model,
                                   r.plant_mismatch_ok, r.objective)


def train_out(d: TrainDefaults, r: TrainRequest, fields: dict) -> Path:
    """The run folder: ``--out``, else ``train.out`` filled with the run's fields."""
    return Path(r.out or str(d.out).format(**fields))


def members_batch(p: Params, d: TrainDefaults, c: TrainConfig, r: TrainRequest):
    """`mlddpg train --members FILE`: the members carry their seeds (and prefixes: --size is
    the prefix of a member without one), and learn offline from a fixed ERD
    (``build.members_run``)."""
    from mlddpg.build.members_run import members_built

    clash = [flag for flag, v in (("--seeds", r.seeds), ("--online", r.online),
                                  ("--replay", r.replay), ("--env", r.env), ("--warmup", r.warmup))
             if v not in (None, False)]
    if clash:
        raise UserError(f"--members gives each member its seed and learns offline: no {', '.join(clash)}")
    return members_built(p, d, c, r.members, Path(r.data or d.data), r.out, r.objective,
                         r.plant_mismatch_ok, r.model)
