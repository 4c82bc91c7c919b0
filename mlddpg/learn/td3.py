"""TD3 (Fujimoto, van Hoof & Meger 2018) and TD3+BC (Fujimoto & Gu 2021) as learners under any
layer 1: each loss written once, per seed (K,), in the scaled action space.

TD3 changes three things in DDPG's update (``learn.ddpg``): two critics and the smaller of their
target values (clipped double Q), noise on the target policy's action (target policy smoothing),
and an actor update (with the target updates) every ``policy_delay`` critic updates. TD3+BC
adds a behaviour-cloning term to TD3's actor loss. Layer 1 is shared the way DDPG shares it:
each network has its own copy (ML-DDPG's frozen one, or learned); the second critic starts
from its own draw (stream "agent-init-critic2"). The saturation penalty (Sec. III-D) applies
to every learner's actor loss. docs/method.md#learners gives the formulas and choices.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import torch

from mlddpg.common.seeding import torch_generator
from mlddpg.config.params import NetworkConfig, TrainConfig
from mlddpg.data.replay import Batch
from mlddpg.learn.ddpg import (
    Learner,
    actor_loss,
    critic_update,
    make_learner,
    saturation_penalty,
    soft_update,
    with_target,
)
from mlddpg.learn.member_values import MemberValues, per_member
from mlddpg.learn.nets import Actor, Critic, actor_critic, frozen_stats
from mlddpg.learn.optim import Adam


def smoothed_target_action(actor_target: Actor, next_obs: torch.Tensor, noise: torch.Tensor,
                           clip: float, bound: float) -> torch.Tensor:
    """a' = clip(pi'(o') + clip(eps, -c, c), -bound, bound), eps ~ N(0, sigma^2) drawn by the
    caller (``noise``, (K, B, p)); ``bound`` the saturation penalty's, the actuator's limit in
    scaled units (TD3's target policy smoothing)."""
    c = per_member(clip, noise)
    return (actor_target(next_obs) + noise.clamp(-c, c)).clamp(-bound, bound)


def twin_critic_loss(critics: Sequence[Critic], targets: Sequence[Critic], actor_target: Actor,
                     batch: Batch, noise: torch.Tensor, gamma: float, l2: float, clip: float,
                     bound: float) -> torch.Tensor:
    """Per seed (K,): sum_i mean_B (y - Q_i(o, a))^2 + (lambda_c / 2) sum_i sum ||W_i||^2 with
    y = r + gamma (1 - terminal) min_i Q'_i(o', a'), a' the smoothed target action (TD3's
    clipped double Q; the L2 term is DDPG's ``critic_loss``'s on each critic)."""
    with torch.no_grad():
        a2 = smoothed_target_action(actor_target, batch.next_obs, noise, clip, bound)
        q2 = torch.minimum(targets[0](batch.next_obs, a2), targets[1](batch.next_obs, a2))
        y = batch.reward + gamma * (1.0 - batch.terminal) * q2
    loss = sum((y - c(batch.obs, batch.action)).square().mean(-1) for c in critics)
    return loss + 0.5 * l2 * sum(w.square().sum((1, 2)) for c in critics for w in c.weights())


def td3bc_actor_loss(actor: Actor, critic: Critic, batch: Batch, alpha: float, weight: float,
                     bound: float) -> torch.Tensor:
    """Per seed (K,): mean_B [-lambda Q_1(o, pi(o)) + mean_j (pi_j(o) - a_j)^2
    + lambda_a saturation_penalty(pi(o))], lambda = alpha / mean_B |Q_1(o, pi(o))| (detached)
    (TD3+BC's actor loss; the squared error averaged over action components, as the authors'
    code does, with the saturation penalty of Sec. III-D added)."""
    pi = actor(batch.obs)
    with frozen_stats(critic):
        q = critic(batch.obs, pi)
    # alpha times the reciprocal: what ``alpha / tensor`` computes for a number alpha, so a
    # per-member alpha gives the same bits
    lam = per_member(alpha, q) * q.abs().mean(-1, keepdim=True).detach().reciprocal()
    bc = (pi - batch.action).square().mean(-1)
    return (-lam * q + bc + per_member(weight, q) * saturation_penalty(pi, bound)).mean(-1)


@dataclass
class TwinLearner(Learner):
    """DDPG's learner plus the second critic, its target and the target-noise streams; the
    critic's Adam covers both critics."""

    critic2: Critic | None = None
    critic2_target: Critic | None = None
    noise_gens: list[torch.Generator] = field(default_factory=list)

    def modules(self) -> dict[str, torch.nn.Module]:
        return super().modules() | {"critic2": self.critic2, "critic2_target": self.critic2_target}

    def state(self) -> dict:
        return super().state() | {"noise_gens": [g.get_state() for g in self.noise_gens]}

    def load_state(self, state: dict) -> None:
        super().load_state(state)
        for g, s in zip(self.noise_gens, state["noise_gens"], strict=True):
            g.set_state(s)


def make_twin_learner(obs_dim: int, act_dim: int, seeds: Sequence[int], net: NetworkConfig,
                      cfg: TrainConfig, layer1: dict | None = None,
                      obs: torch.Tensor | None = None, values: MemberValues | None = None) -> TwinLearner:
    """DDPG's learner (the same draws for actor and first critic), plus a second critic."""
    base = make_learner(obs_dim, act_dim, seeds, net, cfg, layer1, obs, values)
    gens = [torch_generator(s, "agent-init-critic2") for s in seeds]
    _, critic2 = actor_critic(len(seeds), obs_dim, act_dim, gens, net, cfg.saturation_bound)
    critic2, target2 = with_target(critic2, net, layer1, obs)
    params = base.critic_opt.params + [p for p in critic2.parameters() if p.requires_grad]
    return TwinLearner(base.seeds, base.actor, base.critic, base.actor_target, base.critic_target,
                       base.actor_opt, Adam(params, base.values.critic_lr), base.gens, values=base.values,
                       critic2=critic2,
                       critic2_target=target2,
                       noise_gens=[torch_generator(s, "target-noise") for s in seeds])


def target_noise(learner: TwinLearner, shape: tuple[int, int], sigma: float | torch.Tensor) -> torch.Tensor:
    """eps ~ N(0, sigma^2), (K, B, p), seed k from its own "target-noise" stream (``sigma`` one
    value, or one per member (K,))."""
    eps = torch.stack([torch.randn(shape, generator=g) for g in learner.noise_gens])
    return eps * per_member(sigma, eps)


def learning_step(learner: TwinLearner, batch: Batch, noise: torch.Tensor, cfg: TrainConfig,
                  update_actor: bool, bc: bool) -> tuple[torch.Tensor, torch.Tensor]:
    """One TD3 (DDPG's ``actor_loss`` on the first critic) or, with ``bc``, TD3+BC step (each
    member's values: ``learner.values``):
    a critic update on both critics; with ``update_actor`` an actor update (with the updated
    first critic) and the soft updates of
    every target. Returns the per-seed losses (K,) before the updates (the actor's 0 when it
    was not updated)."""
    v = learner.values
    critics, targets = (learner.critic, learner.critic2), (learner.critic_target, learner.critic2_target)
    closs = twin_critic_loss(critics, targets, learner.actor_target, batch, noise, cfg.gamma,
                             v.critic_l2, v.noise_clip, cfg.saturation_bound)
    critic_update(learner, closs, batch)
    if not update_actor:
        return closs.detach(), torch.zeros_like(closs).detach()
    if not bc:
        aloss = actor_loss(learner.actor, learner.critic, batch.obs, v.saturation_weight,
                           cfg.saturation_bound)
    else:
        aloss = td3bc_actor_loss(learner.actor, learner.critic, batch, v.alpha, v.saturation_weight,
                                 cfg.saturation_bound)
    learner.actor_opt.step(torch.autograd.grad(aloss.sum(), learner.actor_opt.params))
    soft_update(learner.actor_target, learner.actor, v.tau)
    for t, c in zip(targets, critics):
        soft_update(t, c, v.tau)
    return closs.detach(), aloss.detach()
