"""DDPG and ML-DDPG's update: each loss written once (the paper's DDPG background and
Sec. III-D).

ML-DDPG is this update after copying the pre-trained model's layer 1 (weights, bias and batch
norm) into layer 1 of actor and critic and freezing it (the paper's ML-DDPG section). One learning
step = one critic update and one actor update on one uniform mini-batch, then soft target updates.
Every engine (eager or compiled, ``mlddpg.learn.engine``) differentiates exactly these functions.
docs/method.md gives each formula with its provenance.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from dataclasses import dataclass, field

import torch

from mlddpg.common.seeding import torch_generator
from mlddpg.config.params import NetworkConfig, TrainConfig
from mlddpg.data.replay import Batch
from mlddpg.learn.auxiliary import Auxiliary, auxiliary_loss
from mlddpg.learn.member_values import MemberValues, per_member, uniform
from mlddpg.learn.nets import Actor, Critic, actor_critic, batch_norms, frozen_stats, running_stats
from mlddpg.learn.optim import Adam


def saturation_penalty(a: torch.Tensor, bound: float) -> torch.Tensor:
    """sum_j (max(a_j - bound, 0) + max(-a_j - bound, 0))^2 per sample (Sec. III-D)."""
    return (torch.relu(a - bound) + torch.relu(-a - bound)).square().sum(-1)


def critic_loss(critic: Critic, critic_target: Critic, actor_target: Actor, batch: Batch,
                gamma: float, l2: float) -> torch.Tensor:
    """Per seed (K,): mean_B (r + gamma (1 - terminal) Q'(o', pi'(o')) - Q(o, a))^2
    + (lambda_c / 2) sum ||W||^2 (the paper's DDPG background, docs/method.md#critic; the
    bootstrap is cut only where the episode terminated, never at a time-limit cut)."""
    with torch.no_grad():
        y = batch.reward + gamma * (1.0 - batch.terminal) * critic_target(
            batch.next_obs, actor_target(batch.next_obs))
    td = (y - critic(batch.obs, batch.action)).square().mean(-1)
    return td + 0.5 * l2 * sum(w.square().sum((1, 2)) for w in critic.weights())


def actor_loss(actor: Actor, critic: Critic, o: torch.Tensor, weight: float,
               bound: float) -> torch.Tensor:
    """Per seed (K,): mean_B [-Q(o, pi(o)) + lambda_a * saturation_penalty(pi(o))] (the paper's
    DDPG background and Sec. III-D); the critic's batch norm uses the batch statistics and
    leaves its running ones (``network.bn_actor_loss: running``: its running ones)."""
    pi = actor(o)
    with frozen_stats(critic), running_stats(critic, critic.actor_loss_running):
        q = critic(o, pi)
    return (-q + per_member(weight, q) * saturation_penalty(pi, bound)).mean(-1)


@torch.no_grad()
def soft_update(target: torch.nn.Module, online: torch.nn.Module, tau: float | torch.Tensor) -> None:
    """w- <- (1 - tau) w- + tau w for every parameter and batch-norm statistic
    (docs/method.md#soft-target-updates); ``tau`` one rate, or one per member (K,)."""
    t = list(target.parameters()) + list(target.buffers())
    o = list(online.parameters()) + list(online.buffers())
    if not isinstance(tau, torch.Tensor):
        torch._foreach_lerp_(t, o, tau)
        return
    # one lerp per tensor: compiled, these fuse into the generated kernels (a _foreach_lerp_ of
    # tensor weights runs outside them, through inductor's fallback); eager, the same kernel
    for x, y in zip(t, o, strict=True):
        x.lerp_(y, per_member(tau, x))


@dataclass
class Learner:
    """Actor, critic, their targets and Adam states for K seeds, plus the batch streams."""

    seeds: tuple[int, ...]
    actor: Actor
    critic: Critic
    actor_target: Actor
    critic_target: Critic
    actor_opt: Adam
    critic_opt: Adam
    gens: list[torch.Generator] = field(default_factory=list)
    aux: Auxiliary | None = None  # train.layer1_mode auxiliary (learn/auxiliary.py)
    values: MemberValues | None = None  # each member's hyperparameters (learn/member_values.py)

    def modules(self) -> dict[str, torch.nn.Module]:
        return {"actor": self.actor, "critic": self.critic, "actor_target": self.actor_target,
                "critic_target": self.critic_target}

    def state(self) -> dict:
        out = {k: m.state_dict() for k, m in self.modules().items()}
        out |= {} if self.aux is None else {"aux": self.aux.state()}
        return out | {"actor_opt": self.actor_opt.state(), "critic_opt": self.critic_opt.state(),
                      "gens": [g.get_state() for g in self.gens]}

    def load_state(self, state: dict) -> None:
        for k, m in self.modules().items():
            m.load_state_dict(state[k])
        if self.aux is not None:
            self.aux.load_state(state["aux"])
        self.actor_opt.load_state(state["actor_opt"])
        self.critic_opt.load_state(state["critic_opt"])
        for g, s in zip(self.gens, state["gens"], strict=True):
            g.set_state(s)


def _trainable(module: torch.nn.Module) -> list[torch.Tensor]:
    return [p for p in module.parameters() if p.requires_grad]


def with_target(module: torch.nn.Module, net: NetworkConfig, layer1: dict | None,
                obs: torch.Tensor | None) -> tuple[torch.nn.Module, torch.nn.Module]:
    """``module`` (an actor or a critic) with its layer 1 as the run asks: ``layer1``
    copied in and frozen (ML-DDPG), or a learned one whose batch-norm statistics start at the
    observations' where ``net.data_stats``; then its target copy, which takes no gradients and
    normalises with its running statistics (``network.bn_target: batch``: with each batch's
    own, its running ones never read)."""
    if layer1 is None and net.data_stats:
        if obs is None:
            raise ValueError("network.bn_init: data and bn_placement: fixed need the observations")
        module.state.start_stats(obs)
    if layer1 is not None:
        module.state.load_state_dict(layer1)
        module.state.freeze()
    target = copy.deepcopy(module).eval()
    for p in target.parameters():
        p.requires_grad_(False)
    if net.bn_target == "batch":
        target.train()
        for m in batch_norms(target):
            m.update_stats = False
    return module.train(), target


def make_learner(obs_dim: int, act_dim: int, seeds: Sequence[int], net: NetworkConfig,
                 cfg: TrainConfig, layer1: dict | None = None,
                 obs: torch.Tensor | None = None, values: MemberValues | None = None) -> Learner:
    """Initialise per seed; with ``layer1`` (ML-DDPG) copy it into both and freeze it.

    DDPG and ML-DDPG of the same seed share the initialisation of every other layer. With
    ``network.bn_init: data`` the observations ``obs`` (N, n) start the batch-norm statistics
    of a layer 1 that is learned here, before the targets are copied (with
    ``bn_placement: fixed`` they are its fixed standardisation). ``values``: each member's
    hyperparameters (default: ``cfg``'s for every seed).
    """
    values = uniform(len(seeds), cfg) if values is None else values
    gens = [torch_generator(s, "agent-init") for s in seeds]
    actor, critic = actor_critic(len(seeds), obs_dim, act_dim, gens, net, cfg.saturation_bound)
    actor, actor_target = with_target(actor, net, layer1, obs)
    critic, critic_target = with_target(critic, net, layer1, obs)
    return Learner(tuple(seeds), actor, critic, actor_target, critic_target,
                   Adam(_trainable(actor), values.actor_lr), Adam(_trainable(critic), values.critic_lr),
                   [torch_generator(s, "train-batches") for s in seeds], values=values)


def critic_update(learner: Learner, closs: torch.Tensor, batch: Batch) -> None:
    """The critic's Adam step on sum_k L_critic; with ``learner.aux`` (layer-1 mode auxiliary) the
    objective's loss joins the same gradient: the critic and its shared layer 1 move by
    L_critic + aux_weight * L_objective, the objective's head by the same gradient (its own
    Adam), then the objective's ``after_step`` (an EMA copy's update)."""
    aux = learner.aux
    if aux is None:
        learner.critic_opt.step(torch.autograd.grad(closs.sum(), learner.critic_opt.params))
        return
    total = (closs + aux.weight * auxiliary_loss(aux, batch)).sum()
    grads = torch.autograd.grad(total, learner.critic_opt.params + aux.opt.params)
    n = len(learner.critic_opt.params)
    learner.critic_opt.step(grads[:n])
    aux.opt.step(grads[n:])
    if aux.objective.after_step is not None:
        aux.objective.after_step(aux.model, aux.cfg)


def learning_step(learner: Learner, batch: Batch, cfg: TrainConfig) -> tuple[torch.Tensor, torch.Tensor]:
    """One critic update, one actor update (with the updated critic), soft target updates.

    Returns the per-seed losses (K,) before the updates.
    """
    v = learner.values
    closs = critic_loss(learner.critic, learner.critic_target, learner.actor_target, batch, cfg.gamma,
                        v.critic_l2)
    critic_update(learner, closs, batch)
    aloss = actor_loss(learner.actor, learner.critic, batch.obs, v.saturation_weight, cfg.saturation_bound)
    learner.actor_opt.step(torch.autograd.grad(aloss.sum(), learner.actor_opt.params))
    soft_update(learner.actor_target, learner.actor, v.tau)
    soft_update(learner.critic_target, learner.critic, v.tau)
    return closs.detach(), aloss.detach()
