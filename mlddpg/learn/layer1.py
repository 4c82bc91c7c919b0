"""Where an algorithm's layer 1 comes from (``config.algorithms.Algorithm.layer1``), one provider
per kind.

``learned``: none (DDPG trains layer 1). ``pretrained``: the model network's layer 1 from a
model file pre-trained on the same ERD prefix, seeds and network (ML-DDPG). ``random``: a
fresh frozen layer normalised by the prefix's own inputs (a control).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import torch

from mlddpg.common.errors import UserError
from mlddpg.config.algorithms import Layer1Kind
from mlddpg.config.params import NetworkConfig
from mlddpg.data.erd import ERD
from mlddpg.learn import pretrain


@dataclass(frozen=True)
class Layer1Request:
    data: ERD                 # the ERD prefix the run learns from
    obs: str
    seeds: tuple[int, ...]
    network: NetworkConfig
    model: Path | None        # the model file, for ``pretrained``
    objective: str = "predictive"  # what the model must have been pre-trained with


def _learned(req: Layer1Request) -> None:
    return None


def _pretrained(req: Layer1Request) -> dict[str, torch.Tensor]:
    if req.model is None:
        raise UserError("this algorithm needs a pre-trained model (--model)")
    blob = pretrain.load(req.model)
    env, width = req.data.meta["env"], req.data.obs(req.obs)[0].shape[1]
    other_plant = blob.get("env", env) != env
    if other_plant or (blob["obs_dim"] != width and blob["obs_type"] == req.obs):
        raise UserError(f"{req.model}: model was pre-trained on another plant's data "
                        f"({blob.get('env', '?')}, {blob['obs_dim']} inputs), not {env}'s "
                        f"({width} inputs of o_{req.obs})")
    if blob["obs_type"] != req.obs:
        raise UserError(f"{req.model}: model was pre-trained on o_{blob['obs_type']}, not o_{req.obs}")
    have = pretrain.model_objective(blob)
    if have != req.objective:
        raise UserError(f"{req.model}: model was pre-trained with objective {have}, not "
                        f"{req.objective} (--objective)")
    trained, size, seed = blob.get("erd", {}), req.data.size, req.data.meta["seed"]
    if (trained.get("size"), trained.get("seed")) != (size, seed):
        raise UserError(f"{req.model}: model was pre-trained on {trained.get('size')} transitions of "
                        f"the seed-{trained.get('seed')} ERD, not {size} of seed {seed}")
    return pretrain.layer1_weights(blob, req.seeds, req.network, str(req.model))


def _random(req: Layer1Request) -> dict[str, torch.Tensor]:
    return pretrain.random_layer1_weights(req.data, req.obs, req.seeds, req.network)


PROVIDERS: dict[Layer1Kind, Callable[[Layer1Request], dict | None]] = {
    "learned": _learned, "pretrained": _pretrained, "random": _random}


def weights(kind: Layer1Kind, req: Layer1Request) -> dict[str, torch.Tensor] | None:
    return PROVIDERS[kind](req)
