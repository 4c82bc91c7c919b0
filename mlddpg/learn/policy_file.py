"""policy.pt, a finished run's final actor and critic (all its seeds): writer and reader.

Version 2 records the run's identity once (``run``), its hyperparameters (``train``,
``network``), the plant it learned on (``plant``, from its ERD) and the action scaling.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

import mlddpg
from mlddpg.common.atomic import read_torch, save_torch
from mlddpg.common.errors import DataError
from mlddpg.common.schema import build
from mlddpg.config.params import NetworkConfig
from mlddpg.learn.nets import Actor, Critic, actor_critic, select_seeds
from mlddpg.runs import layout
from mlddpg.runs.spec import RunSpec

POLICY_FORMAT, POLICY_VERSION = "mlddpg-policy", 2


@dataclass
class PolicyFile:
    spec: RunSpec
    train: dict             # the run's TrainConfig as a mapping
    plant: dict             # the plant's constants (the ERD's)
    actor: Actor
    critic: Critic
    action_mean: np.ndarray
    action_std: np.ndarray
    step: int | None = None   # a snapshot's learning step (None: the final policy)

    @property
    def seeds(self) -> list[int]:
        return list(self.spec.seeds)


def save_policy(path: Path, spec: RunSpec, record: dict, actor: Actor, critic: Critic,
                action_mean: np.ndarray, action_std: np.ndarray, step: int | None = None) -> None:
    """``record``: the run's ``train``, ``network``, ``plant`` and ``engine`` mappings;
    ``step``: the learning step of a snapshot (policies/step-<n>.pt; a final policy has none)."""
    obs_dim, act_dim = actor.state.linear.weight.shape[1], actor.out.weight.shape[2]
    save_torch({"format": POLICY_FORMAT, "version": POLICY_VERSION,
                "mlddpg_version": mlddpg.__version__, "run": spec.as_dict(), **record,
                "actor": actor.state_dict(), "critic": critic.state_dict(),
                "action_mean": np.asarray(action_mean).tolist(),
                "action_std": np.asarray(action_std).tolist(),
                "obs_dim": int(obs_dim), "action_dim": int(act_dim)}
               | ({} if step is None else {"step": int(step)}), path)


def _blob(path: Path) -> dict:
    if not path.is_file():
        raise DataError(f"{path}: no final policy (finish `mlddpg train` for this run first)")
    return read_torch(path, "policy file", POLICY_FORMAT, POLICY_VERSION,
                      "retrain the run, or evaluate it with mlddpg 0.1")


def load_policy(run_dir: str | Path, file: str | Path | None = None) -> PolicyFile:
    """Read ``RUN_DIR/policy.pt`` (or the policy file ``file``, e.g. a snapshot); one DataError
    line for a missing, foreign or old file."""
    blob = _blob(Path(file) if file is not None else Path(run_dir) / layout.POLICY)
    spec = RunSpec.from_dict(blob["run"])
    net = build(NetworkConfig, blob["network"], "policy.network")
    k = len(spec.seeds)
    bound = float(blob["train"].get("saturation_bound", 5.0))
    actor, critic = _networks(k, blob["obs_dim"], blob["action_dim"], net, bound,
                              blob["actor"], blob["critic"])
    return PolicyFile(spec, blob["train"], blob["plant"], actor, critic,
                      np.asarray(blob["action_mean"]), np.asarray(blob["action_std"]),
                      blob.get("step"))


def _networks(k: int, obs_dim: int, act_dim: int, net: NetworkConfig, bound: float,
              actor_state: dict, critic_state: dict) -> tuple[Actor, Critic]:
    gens = [torch.Generator().manual_seed(0) for _ in range(k)]  # overwritten by the weights
    actor, critic = actor_critic(k, obs_dim, act_dim, gens, net, bound)
    actor.load_state_dict(actor_state)
    critic.load_state_dict(critic_state)
    return actor.eval(), critic.eval()


def save_members(src: Path, index: Sequence[int], path: Path, spec: RunSpec, record: dict) -> None:
    """The policy of members ``index`` of a batch's policy file ``src`` (a final policy or a
    snapshot) as a policy file of their own, with its run's ``spec`` and ``record``: their
    weights, bit for bit, and each one's action scaling (``data.replay.MemberPrefixes``: the
    members of one run share one prefix, so one scaling)."""
    pol = load_policy(src.parent, src)
    net = build(NetworkConfig, record["network"], "policy.network")
    bound = float(record["train"].get("saturation_bound", 5.0))
    actor, critic = _networks(len(index), pol.actor.state.linear.weight.shape[1],
                              pol.actor.out.weight.shape[2], net, bound,
                              select_seeds(pol.actor, index), select_seeds(pol.critic, index))
    mean, std = (x if x.ndim == 1 else x[index[0]] for x in (pol.action_mean, pol.action_std))
    save_policy(path, spec, record, actor, critic, mean, std, pol.step)
