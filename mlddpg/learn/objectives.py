"""Representation objectives for pre-training layer 1, beside the paper's predictive prior.

Each is one named loss on the same layer 1 (``learn.nets.Layer1``: width, batch norm), so its
frozen layer drops into the same ML-DDPG loop. The paper's own objective, L_m
(``learn.pretrain.model_loss``: next learned state plus lambda_m times reward), is ``predictive``;
the others are the contrasts the paper argues against or never tested:

- ``reconstruction``: an autoencoder, o -> s -> 100 -> o-hat (the paper's reference [7]);
- ``inverse``: inverse dynamics, [s, s'] -> 100 -> a-hat;
- ``reward``: [s, a] -> 100 -> r-hat only (the lambda-only ablation of L_m);
- ``next-observation``: [s, a] -> 100 -> o'-hat (predict the observation, not the learned s');
- ``self-predictive``: L_m with the next learned state of a slowly moving (EMA) copy of layer 1
  as the target (``learn.pretrain.SELF_PREDICTIVE``; the model network is ``EMAModelNetwork``);
- ``multistep``: a latent rollout of ``pretrain.horizon`` steps from layer 1's state, predicting
  each next learned state, reward and termination (MR.Q-style) on windows inside one episode
  (``MultiStepModel``, ``Objective.window``);
- ``sale``: TD7's state-action learned embedding, [z(o), a] -> 100 -> z-hat(o') with layer 1's
  output AvgL1Norm(W BN(o) + b) (``nets.Layer1.use_avg_l1``), frozen so as well.

Every loss returns per-seed (K,) values (loss, first term, second term) as ``model_loss`` does.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import torch
from torch import nn

from mlddpg.data.replay import Batch
from mlddpg.learn.nets import Layer1, Linear, ModelNetwork, frozen_stats


class HeadModel(nn.Module):
    """Layer 1 (o -> s) and one head: relu(W1 x + b1) -> W2 (.) + b2, x built by the objective."""

    def __init__(self, k, obs_dim, head_in, head_out, hidden, gens, batch_norm, momentum,
                 fixed=False):
        super().__init__()
        self.state = Layer1(k, obs_dim, hidden, gens, batch_norm, momentum, fixed=fixed)
        self.hidden = Linear(head_in, hidden, gens)
        self.out = Linear(hidden, head_out, gens)

    def head(self, x: torch.Tensor) -> torch.Tensor:
        return self.out(torch.relu(self.hidden(x)))


def _next_state(model: nn.Module, o2: torch.Tensor) -> torch.Tensor:
    """s' = layer 1 (o'), batch statistics without moving the running ones (as L_m's target)."""
    with frozen_stats(model):
        return model.state(o2)


def reconstruction_loss(model: HeadModel, b: Batch, cfg) -> tuple[torch.Tensor, ...]:
    """mean_B || o - o-hat ||^2, o-hat = head(s), s = layer 1 (o): an autoencoder."""
    err = (b.obs - model.head(model.state(b.obs))).square().sum(-1).mean(-1)
    return err, err, torch.zeros_like(err)


def inverse_loss(model: HeadModel, b: Batch, cfg) -> tuple[torch.Tensor, ...]:
    """mean_B || a - a-hat ||^2, a-hat = head([s, s']): inverse dynamics (a scaled as in
    training, zero mean and unit std of the exploration data)."""
    s, s2 = model.state(b.obs), _next_state(model, b.next_obs)
    err = (b.action - model.head(torch.cat((s, s2), -1))).square().sum(-1).mean(-1)
    return err, err, torch.zeros_like(err)


def reward_loss(model: HeadModel, b: Batch, cfg) -> tuple[torch.Tensor, ...]:
    """mean_B (r - r-hat)^2, r-hat = head([s, a]): L_m without its state term."""
    r_hat = model.head(torch.cat((model.state(b.obs), b.action), -1)).squeeze(-1)
    err = (b.reward - r_hat).square().mean(-1)
    return err, torch.zeros_like(err), err


def next_observation_loss(model: HeadModel, b: Batch, cfg) -> tuple[torch.Tensor, ...]:
    """mean_B || o' - o'-hat ||^2, o'-hat = head([s, a]): predict the next observation."""
    pred = model.head(torch.cat((model.state(b.obs), b.action), -1))
    err = (b.next_obs - pred).square().sum(-1).mean(-1)
    return err, err, torch.zeros_like(err)


class EMAModelNetwork(ModelNetwork):
    """The model network and ``target``, a copy of its layer 1 that follows it slowly,
    s-bar <- (1 - rate) s-bar + rate s after every Adam step (``ema_update``), never by a gradient.

    The copy starts equal to layer 1 (the same initial weights); its batch norm uses the batch
    statistics in training mode, as L_m's target does, and carries layer 1's running statistics
    (copied at every update). Its parameters are left out of the optimiser (``trainable``)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.target = copy.deepcopy(self.state)
        self.target.requires_grad_(False)


class MultiStepModel(ModelNetwork):
    """The model network with a termination head, t_hat = W_t h + b_t (a logit), and its
    latent dynamics ``step`` (z, a) -> (z_hat', r_hat, t_hat) applied to its own predictions."""

    def __init__(self, k, obs_dim, act_dim, hidden, gens, batch_norm, momentum, fixed=False):
        super().__init__(k, obs_dim, act_dim, hidden, gens, batch_norm, momentum, fixed=fixed)
        self.terminal = Linear(hidden, 1, gens)

    def step(self, z: torch.Tensor, a: torch.Tensor) -> tuple[torch.Tensor, ...]:
        h = self.features(z, a)
        return self.next_state(h), self.reward(h).squeeze(-1), self.terminal(h).squeeze(-1)


def multistep_loss(model: MultiStepModel, b: Batch, cfg) -> tuple[torch.Tensor, ...]:
    """On windows (K, B, H) inside one episode: z_0 = layer 1 (o_t), then for h = 0 .. H-1
    (z_{h+1}, r_hat_h, t_hat_h) = step(z_h, a_{t+h}), and

        L = 1/H sum_h [ || z_{h+1} - sg(s_{t+h+1}) ||^2 + lambda_m (r_{t+h+1} - r_hat_h)^2
                        + BCE(t_hat_h, terminal_{t+h}) ]

    with s_{t+h+1} = layer 1 (o_{t+h+1}) (batch statistics, running ones unmoved): the paper's
    L_m unrolled in latent space over H steps, as MR.Q (Fujimoto et al., ICLR 2025) trains its
    encoder (its loss weights and its reward and termination forms are not ours: squared reward
    error weighted by lambda_m, a logistic termination term; data without terminations only
    teach it 0). Returns (loss, state term + termination term, reward term), means over h."""
    k, n, horizon = b.obs.shape[:3]
    with torch.no_grad(), frozen_stats(model):
        target = model.state(b.next_obs.reshape(k, n * horizon, -1)).reshape(k, n, horizon, -1)
    z = model.state(b.obs[:, :, 0])
    state_term = reward_term = term_term = 0.0
    for h in range(horizon):
        z, r_hat, t_hat = model.step(z, b.action[:, :, h])
        state_term = state_term + (target[:, :, h] - z).square().sum(-1).mean(-1)
        reward_term = reward_term + (b.reward[:, :, h] - r_hat).square().mean(-1)
        term_term = term_term + nn.functional.binary_cross_entropy_with_logits(
            t_hat, b.terminal[:, :, h], reduction="none").mean(-1)
    first = (state_term + term_term) / horizon
    return first + cfg.reward_weight * reward_term / horizon, first, reward_term / horizon


@torch.no_grad()
def ema_update(model: EMAModelNetwork, rate: float) -> None:
    """s-bar's parameters <- lerp(s-bar, layer 1, rate); its running statistics <- layer 1's."""
    for t, s in zip(model.target.parameters(), model.state.parameters()):
        t.lerp_(s, rate)
    for t, s in zip(model.target.buffers(), model.state.buffers()):
        t.copy_(s)


def trainable(model: nn.Module) -> list[nn.Parameter]:
    """The parameters an objective's optimiser moves: all but an EMA copy's (``target.``)."""
    return [p for n, p in model.named_parameters() if not n.startswith("target.")]


def sale_loss(model: HeadModel, b: Batch, cfg) -> tuple[torch.Tensor, ...]:
    """mean_B || z_sa - sg(z_{s'}) ||^2 with z_s = AvgL1Norm(W BN(o) + b) (layer 1),
    z_sa = head([z_s, a]) and z_{s'} = layer 1 (o') under stop-gradient, batch statistics
    without moving the running ones: TD7's SALE objective (Fujimoto et al., NeurIPS 2023, its
    Sec. 4.1), with our one-hidden-layer head in place of its three-layer networks and no reward
    term (it has none)."""
    with torch.no_grad():
        target = _next_state(model, b.next_obs)
    pred = model.head(torch.cat((model.state(b.obs), b.action), -1))
    err = (target - pred).square().sum(-1).mean(-1)
    return err, err, torch.zeros_like(err)


@dataclass(frozen=True)
class Objective:
    """One layer-1 objective's loss and, for a head model, its head's (in, out) widths; its
    name is its entry in ``config.algorithms.OBJECTIVES``. ``network``: the model network's
    class where it is not ``ModelNetwork`` (for ``head`` None); ``after_step``: called with
    (model, pretrain config) after every Adam step; ``window``: batches are windows of
    ``pretrain.horizon`` consecutive transitions of one episode; ``layer_output``: layer 1's output,
    ``relu`` or ``avg-l1`` (AvgL1Norm, kept when the layer is frozen into actor and critic)."""

    loss: Callable[..., tuple[torch.Tensor, ...]]
    head: Callable[[int, int, int], tuple[int, int]] | None  # (hidden, obs, act) -> (in, out)
    network: type[ModelNetwork] = ModelNetwork
    after_step: Callable[[nn.Module, object], None] | None = None
    layer_output: str = "relu"
    window: bool = False  # learns from (K, B, pretrain.horizon) windows inside one episode


RECONSTRUCTION = Objective(reconstruction_loss, lambda h, n, p: (h, n))
INVERSE = Objective(inverse_loss, lambda h, n, p: (2 * h, p))
REWARD = Objective(reward_loss, lambda h, n, p: (h + p, 1))
NEXT_OBSERVATION = Objective(next_observation_loss, lambda h, n, p: (h + p, n))
MULTISTEP = Objective(multistep_loss, None, network=MultiStepModel, window=True)
SALE = Objective(sale_loss, lambda h, n, p: (h + p, h), layer_output="avg-l1")


def build_head_model(obj: Objective, k: int, obs_dim: int, act_dim: int, net,
                     gens: Sequence[torch.Generator]) -> HeadModel:
    head_in, head_out = obj.head(net.hidden, obs_dim, act_dim)
    return HeadModel(k, obs_dim, head_in, head_out, net.hidden, gens, net.batch_norm,
                     net.bn_momentum, fixed=net.bn_placement == "fixed")
