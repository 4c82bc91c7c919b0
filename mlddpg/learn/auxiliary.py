"""Layer-1 mode ``auxiliary`` (``train.layer1_mode``): a layer 1 that keeps learning.

The paper freezes the pre-trained layer 1 (mode ``frozen``). In ``auxiliary`` mode the actor,
the critic (both of TD3's) and the objective's model network share one layer 1, which learns
from the critic's loss plus ``train.aux_weight`` times the objective's loss, in one gradient:

    L_layer1 = L_critic + aux_weight * L_objective

The objective's head keeps learning from L_objective (its own Adam, ``pretrain.lr``). The actor
sees the layer's output detached, so the actor's loss never reaches layer 1 (as SAC-AE, Yarats
et al. 2021, and DrQ train their encoders); the target networks' copies of layer 1 follow by
the soft update. With ``--algo mlddpg`` the layer and the head start from the pre-trained model
file; with ``--algo ddpg`` the layer starts from the critic's initialisation and the head fresh.
Layer 1's batch-norm statistics move once per step, with the critic's pass on o.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from dataclasses import dataclass

import torch

from mlddpg.config.params import NetworkConfig, PretrainConfig, TrainConfig
from mlddpg.learn import pretrain
from mlddpg.learn.nets import frozen_stats
from mlddpg.learn.objectives import Objective, trainable
from mlddpg.learn.optim import Adam


@dataclass
class Auxiliary:
    """The objective's model network (its layer 1 the shared one), its head's Adam and the
    settings of its loss."""

    objective: Objective
    model: torch.nn.Module
    opt: Adam
    cfg: PretrainConfig
    weight: float

    def state(self) -> dict:
        return {"model": self.model.state_dict(), "opt": self.opt.state()}

    def load_state(self, state: dict) -> None:
        self.model.load_state_dict(state["model"])
        self.opt.load_state(state["opt"])


def auxiliary_loss(aux: Auxiliary, batch) -> torch.Tensor:
    """Per seed (K,): the objective's loss on the learning step's mini-batch, with layer 1's
    batch statistics and its running ones left where the critic's pass put them."""
    with frozen_stats(aux.model):
        return aux.objective.loss(aux.model, batch, aux.cfg)[0]


def model_network(name: str, k: int, obs_dim: int, act_dim: int, net: NetworkConfig,
                  seeds: Sequence[int], blob: dict | None) -> torch.nn.Module:
    """The objective's model network for seeds ``seeds``: fresh (stream "model-init"), or the
    pre-trained one of model file ``blob`` (``pretrain.seed_state``)."""
    model = pretrain.build_model(k, obs_dim, act_dim, net, seeds, name)
    if blob is not None:
        model.load_state_dict(pretrain.seed_state(blob, seeds, net))
    return model


def attach(learner, model: torch.nn.Module, objective: Objective, cfg: TrainConfig, pcfg: PretrainConfig,
           pretrained: bool):
    """Share one layer 1 between the learner's online networks and ``model`` (the model's own
    where ``pretrained``, else the critic's fresh one), re-copy the targets' layer 1, rebuild
    the Adam states (the actor's without layer 1) and hang the ``Auxiliary`` on the learner."""
    nets = {k: m for k, m in learner.modules().items() if not k.endswith("_target")}
    targets = {k: m for k, m in learner.modules().items() if k.endswith("_target")}
    if pretrained:
        layer = model.state
    else:
        layer = learner.critic.state
        if hasattr(model, "target"):
            model.target = copy.deepcopy(layer).requires_grad_(False)
        model.state = layer
    for m in nets.values():
        m.state = layer
    for t in targets.values():
        t.state = copy.deepcopy(layer).requires_grad_(False).eval()
    learner.actor.detach_state = True
    shared = {id(p) for p in layer.parameters()}
    own = [p for p in learner.actor.parameters() if p.requires_grad and id(p) not in shared]
    learner.actor_opt = Adam(own, learner.values.actor_lr)
    critics = {id(p): p for k, m in nets.items() if k.startswith("critic")
               for p in m.parameters() if p.requires_grad}  # the shared layer once, in order
    learner.critic_opt = Adam(list(critics.values()), learner.values.critic_lr)
    head = [p for p in trainable(model) if id(p) not in shared]
    learner.aux = Auxiliary(objective, model, Adam(head, pcfg.lr), pcfg, cfg.aux_weight)
    return learner
