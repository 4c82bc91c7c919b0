"""Batched networks: every parameter has a leading dimension K, one slice per seed.

The paper's network description (docs/method.md): layer 1 maps the observation o to the
learned state s (100 units); the
actor continues 100 -> 100 -> p linear outputs, the critic [s, a] -> 100 -> 1, the model
network [s, a] -> 100 -> two linear heads (next state, 100; reward, 1).

Our choices (params.yaml ``network``): ReLU hidden units; batch normalisation on the
observation input only, as part of layer 1 (so ML-DDPG copies and freezes it with the layer);
fan-in uniform initialisation, and uniform +-3e-3 for the actor's and critic's output layers
(as in DDPG). Inputs are (K, B, n) tensors; seed k only ever touches slice k.

The ablations of docs/results/fidelity.md vary three of these choices (``network``):
``bn_placement`` (``input``; ``every-layer``: also on the input of the actor's later layers
and on the critic's learned state before the action joins it, our reading of the DDPG paper's
placement; ``fixed``: the input standardised by the ERD's mean and variance, never updated,
no learned scale or shift), ``critic_action`` (``layer2``; ``input``: the action enters the
critic's layer 1, relu(W BN(o) + W_a a + b), W_a learned even where ML-DDPG freezes W and b)
and ``actor_output`` (``linear``; ``tanh``: pi = bound tanh(.), bound the saturation penalty's).
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Sequence

import torch
from torch import nn


def _uniform(shape: tuple[int, ...], bound: float, gens: Sequence[torch.Generator]) -> torch.Tensor:
    return torch.stack([(torch.rand(shape, generator=g) * 2 - 1) * bound for g in gens])


class Linear(nn.Module):
    """y_k = x_k W_k + b_k for each seed k; W (K, n_in, n_out), b (K, 1, n_out)."""

    def __init__(self, n_in: int, n_out: int, gens: Sequence[torch.Generator],
                 bound: float | None = None):
        super().__init__()
        bound = 1.0 / math.sqrt(n_in) if bound is None else bound
        self.weight = nn.Parameter(_uniform((n_in, n_out), bound, gens))
        self.bias = nn.Parameter(_uniform((1, n_out), bound, gens))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        if self.weight.shape[0] == 1 and self.weight.shape[2] == 1:
            # One seed and one output (a Q or reward head): baddbmm takes a matrix-vector path
            # there that rounds otherwise than the batched one of K >= 2. Computed as a batch of
            # two (the copy dropped), a seed's numbers are the same at every K (mlddpg train
            # --seeds 0 and seed 0 of --seeds 0-6 give one curve; tests/test_batch_members.py).
            return torch.baddbmm(*(torch.cat((t, t)) for t in (self.bias, x, self.weight)))[:1]
        return torch.baddbmm(self.bias, x, self.weight)


class BatchNorm(nn.Module):
    """Batch normalisation over the batch axis (dim 1), separately per seed and feature.

    Training mode normalises with the batch statistics and, when ``update_stats`` is on,
    moves the running statistics by ``momentum``; evaluation mode uses the running ones.
    ``fixed``: a fixed standardisation, always the running statistics (set once from the data,
    ``Layer1.start_stats``), scale 1 and shift 0 never learned. ``use_running`` (set by
    ``running_stats``) makes training mode use the running statistics too, none moved.
    """

    def __init__(self, k: int, dim: int, momentum: float, eps: float = 1e-5, fixed: bool = False):
        super().__init__()
        self.momentum, self.eps, self.fixed = momentum, eps, fixed
        self.weight = nn.Parameter(torch.ones(k, 1, dim), requires_grad=not fixed)
        self.bias = nn.Parameter(torch.zeros(k, 1, dim), requires_grad=not fixed)
        self.register_buffer("running_mean", torch.zeros(k, 1, dim))
        self.register_buffer("running_var", torch.ones(k, 1, dim))
        self.update_stats = True
        self.use_running = False

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        if self.training and not self.fixed and not self.use_running:
            # two plain reductions: torch.var_mean over dim 1 is ~20x slower here
            mean = x.mean(dim=1, keepdim=True)
            var = (x - mean).square().mean(dim=1, keepdim=True)
            if self.update_stats:
                with torch.no_grad():
                    n = x.shape[1]
                    self.running_mean.lerp_(mean, self.momentum)
                    self.running_var.lerp_(var * n / max(n - 1, 1), self.momentum)
        else:
            mean, var = self.running_mean, self.running_var
        return (x - mean) * torch.rsqrt(var + self.eps) * self.weight + self.bias


def batch_norms(module: nn.Module) -> list[BatchNorm]:
    """The batch-norm layers inside ``module``."""
    return [m for m in module.modules() if isinstance(m, BatchNorm)]


@contextlib.contextmanager
def frozen_stats(module: nn.Module):
    """Batch norm inside uses batch statistics but leaves its running statistics alone."""
    norms = batch_norms(module)
    for m in norms:
        m.update_stats = False
    try:
        yield
    finally:
        for m in norms:
            m.update_stats = True


@contextlib.contextmanager
def running_stats(module: nn.Module, on: bool = True):
    """With ``on``, batch norm inside uses its running statistics even in training mode (none
    moved); without, nothing changes."""
    norms = batch_norms(module) if on else []
    for m in norms:
        m.use_running = True
    try:
        yield
    finally:
        for m in norms:
            m.use_running = False


def avg_l1_norm(x: torch.Tensor, eps: float = 1e-8) -> torch.Tensor:
    """AvgL1Norm(x) = x / max(mean_i |x_i|, eps) over the feature axis (TD7, Fujimoto et al.
    2023, its SALE section)."""
    return x / x.abs().mean(-1, keepdim=True).clamp_min(eps)


class Layer1(nn.Module):
    """Layer 1, o -> s = relu(W BN(o) + b): the learned state (100 units).

    A layer pre-trained with ``sale`` is s = AvgL1Norm(W BN(o) + b) instead (``use_avg_l1``):
    its state dict then carries the (K,) buffer ``avg_l1_flag``, and loading such a state dict into
    any layer switches it to the same output, so the actor and critic a frozen SALE layer is
    copied into (and a policy file read back) compute what pre-training computed."""

    def __init__(self, k: int, obs_dim: int, hidden: int, gens, batch_norm: bool, momentum: float,
                 fixed: bool = False):
        super().__init__()
        self.norm = BatchNorm(k, obs_dim, momentum, fixed=fixed) if batch_norm else None
        self.linear = Linear(obs_dim, hidden, gens)
        self.frozen = False
        self.avg_l1 = False

    def use_avg_l1(self) -> Layer1:
        """Switch the output to AvgL1Norm(W BN(o) + b), recorded in the state dict."""
        if not self.avg_l1:
            self.register_buffer("avg_l1_flag", torch.ones(self.linear.weight.shape[0]))
            self.avg_l1 = True
        return self

    def _load_from_state_dict(self, state_dict, prefix, *args, **kwargs):
        if prefix + "avg_l1_flag" in state_dict:
            self.use_avg_l1()
        super()._load_from_state_dict(state_dict, prefix, *args, **kwargs)

    def pre_activation(self, o: torch.Tensor) -> torch.Tensor:
        """W BN(o) + b."""
        return self.linear(self.norm(o) if self.norm is not None else o)

    def activate(self, pre: torch.Tensor) -> torch.Tensor:
        """The layer's output nonlinearity: relu, or AvgL1Norm for a SALE layer."""
        return avg_l1_norm(pre) if self.avg_l1 else torch.relu(pre)

    def forward(self, o: torch.Tensor) -> torch.Tensor:
        return self.activate(self.pre_activation(o))

    @torch.no_grad()
    def start_stats(self, obs: torch.Tensor) -> None:
        """Start batch norm's running statistics at the mean and (unbiased) variance of the
        observations instead of (0, 1) (``network.bn_init: data``): ``obs`` (N, n) for every
        seed, or (K, N, n), seed k from its own, or a sequence of K (N_k, n), member k from its
        own prefix (``data.replay.MemberPrefixes``)."""
        if self.norm is not None:
            k = self.norm.running_mean.shape[0]
            if isinstance(obs, (tuple, list)):
                mean, var = torch.stack([o.mean(-2) for o in obs]), torch.stack([o.var(-2) for o in obs])
            else:
                mean, var = obs.mean(-2), obs.var(-2)
            self.norm.running_mean.copy_(mean.reshape(-1, 1, mean.shape[-1]).expand(k, 1, -1))
            self.norm.running_var.copy_(var.reshape(-1, 1, var.shape[-1]).expand(k, 1, -1))

    def freeze(self) -> None:
        """Fix the map o -> s: no gradients, and batch norm always on its running statistics."""
        self.frozen = True
        for p in self.parameters():
            p.requires_grad_(False)
        super().train(False)

    def train(self, mode: bool = True):
        return super().train(mode and not self.frozen)


def _identity(x: torch.Tensor) -> torch.Tensor:
    return x


class Actor(nn.Module):
    """pi(o) = W3 relu(W2 s + b2) + b3, s = layer 1 (o); outputs in the scaled action space.

    ``placement="every-layer"`` normalises the input of W2 and W3 too; ``output="tanh"`` bounds
    the output, pi = bound tanh(W3 h + b3) (the module docstring)."""

    def __init__(self, k, obs_dim, act_dim, hidden, gens, batch_norm, momentum, *,
                 placement: str = "input", output: str = "linear", bound: float = 5.0):
        super().__init__()
        self.state = Layer1(k, obs_dim, hidden, gens, batch_norm, momentum,
                                fixed=placement == "fixed")
        self.hidden = Linear(hidden, hidden, gens)
        self.out = Linear(hidden, act_dim, gens, bound=3e-3)
        every = batch_norm and placement == "every-layer"
        self.norms = nn.ModuleList([BatchNorm(k, hidden, momentum) for _ in range(2)]) if every else None
        self.output, self.bound = output, bound
        self.detach_state = False  # layer-1 mode auxiliary: layer 1 shared, the actor's loss kept off it

    def learned_state(self, o: torch.Tensor) -> torch.Tensor:
        """s = layer 1 (o); with ``detach_state`` detached and without moving the (shared)
        layer's batch-norm statistics."""
        if not self.detach_state:
            return self.state(o)
        with frozen_stats(self.state):
            return self.state(o).detach()

    def forward(self, o: torch.Tensor) -> torch.Tensor:
        n1, n2 = (self.norms[0], self.norms[1]) if self.norms is not None else (_identity, _identity)
        y = self.out(n2(torch.relu(self.hidden(n1(self.learned_state(o))))))
        return self.bound * torch.tanh(y) if self.output == "tanh" else y

    @torch.no_grad()
    def _greedy_forward(self, o: torch.Tensor) -> torch.Tensor:
        """``forward`` in evaluation mode (running statistics, none moved), the mode restored."""
        was = self.training
        self.eval()
        try:
            return self.forward(o)
        finally:
            self.train(was)

    def greedy(self):
        """The evaluation-mode policy as a plain function on (K, 1, n) -> (K, 1, p), for rollouts.

        It computes ``forward`` in evaluation mode with batch normalisation folded into one
        multiply-add (equal to the module's output to float rounding) and without the module
        call overhead, which is most of the cost of a single-step forward. It reads the weights
        as they are now. Options other than the defaults take the module's own forward.
        """
        if self.norms is not None or self.output != "linear" or self.state.avg_l1:
            return self._greedy_forward
        norm, lin = self.state.norm, self.state.linear
        w = [t.detach() for t in (lin.bias, lin.weight, self.hidden.bias, self.hidden.weight,
                                  self.out.bias, self.out.weight)]
        if norm is not None:
            with torch.no_grad():
                scale = torch.rsqrt(norm.running_var + norm.eps) * norm.weight
                shift = norm.bias - norm.running_mean * scale

        def act(o: torch.Tensor) -> torch.Tensor:  # detached weights: no graph is recorded
            x = torch.addcmul(shift, o, scale) if norm is not None else o
            h = torch.baddbmm(w[0], x, w[1]).relu_()
            h = torch.baddbmm(w[2], h, w[3]).relu_()
            return torch.baddbmm(w[4], h, w[5])

        return act


class Critic(nn.Module):
    """Q(o, a) = W3 relu(W2 [s, a] + b2) + b3, s = layer 1 (o).

    ``action_at="input"``: s = relu(W BN(o) + W_a a + b), Q = W3 relu(W2 s + b2) + b3;
    ``placement="every-layer"`` normalises s before the action joins it (the module docstring).
    """

    def __init__(self, k, obs_dim, act_dim, hidden, gens, batch_norm, momentum, *,
                 placement: str = "input", action_at: str = "layer2"):
        super().__init__()
        self.state = Layer1(k, obs_dim, hidden, gens, batch_norm, momentum,
                                fixed=placement == "fixed")
        self.action_in = None
        if action_at == "input":
            self.action_in = nn.Parameter(_uniform((act_dim, hidden), 1.0 / math.sqrt(obs_dim + act_dim),
                                                   gens))
        self.hidden = Linear(hidden + (act_dim if self.action_in is None else 0), hidden, gens)
        self.out = Linear(hidden, 1, gens, bound=3e-3)
        every = batch_norm and placement == "every-layer"
        self.norm = BatchNorm(k, hidden, momentum) if every else None
        self.actor_loss_running = False  # network.bn_actor_loss: running (ddpg.actor_loss)

    def forward(self, o: torch.Tensor, a: torch.Tensor) -> torch.Tensor:
        if self.action_in is not None:
            s = self.state.activate(torch.baddbmm(self.state.pre_activation(o), a, self.action_in))
            x = self.norm(s) if self.norm is not None else s
        else:
            s = self.state(o)
            x = torch.cat((self.norm(s) if self.norm is not None else s, a), dim=-1)
        return self.out(torch.relu(self.hidden(x))).squeeze(-1)

    def weights(self) -> list[torch.Tensor]:
        """The weight matrices the L2 penalty acts on (not biases, not batch norm)."""
        mats = [m.weight for m in (self.state.linear, self.hidden, self.out)]
        return [w for w in mats + ([self.action_in] if self.action_in is not None else [])
                if w.requires_grad]


def actor_critic(k: int, obs_dim: int, act_dim: int, gens, net, bound: float) -> tuple[Actor, Critic]:
    """The actor and critic of ``network`` options ``net`` (a NetworkConfig), K seeds;
    ``bound`` the saturation penalty's (a tanh actor's range). ``network.bn_affine: false``
    leaves every batch norm's scale at 1 and shift at 0 (not learned)."""
    args = (k, obs_dim, act_dim, net.hidden, gens, net.batch_norm, net.bn_momentum)
    actor = Actor(*args, placement=net.bn_placement, output=net.actor_output, bound=bound)
    critic = Critic(*args, placement=net.bn_placement, action_at=net.critic_action)
    critic.actor_loss_running = net.bn_actor_loss == "running"
    if not net.bn_affine:
        for m in batch_norms(actor) + batch_norms(critic):
            m.weight.requires_grad_(False)
            m.bias.requires_grad_(False)
    return actor, critic


class ModelNetwork(nn.Module):
    """ML-DDPG's model network (docs/method.md#model-network-and-model-loss): s = layer 1 (o),
    h = relu(W2 [s, a] + b2), s_hat' = W_s h + b_s (100), r_hat = W_r h + b_r (1)."""

    def __init__(self, k, obs_dim, act_dim, hidden, gens, batch_norm, momentum, fixed=False):
        super().__init__()
        self.state = Layer1(k, obs_dim, hidden, gens, batch_norm, momentum, fixed=fixed)
        self.hidden = Linear(hidden + act_dim, hidden, gens)
        self.next_state = Linear(hidden, hidden, gens)
        self.reward = Linear(hidden, 1, gens)

    def features(self, s: torch.Tensor, a: torch.Tensor) -> torch.Tensor:
        """h = relu(W2 [s, a] + b2), from a learned state s (the heads' shared input)."""
        return torch.relu(self.hidden(torch.cat((s, a), dim=-1)))

    def forward(self, o: torch.Tensor, a: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        h = self.features(self.state(o), a)
        return self.next_state(h), self.reward(h).squeeze(-1)


def select_seeds(module: nn.Module, index: Sequence[int]) -> dict[str, torch.Tensor]:
    """State dict of the seeds at ``index`` (for the batch-independence test and exports)."""
    idx = torch.as_tensor(list(index))
    return {k: v.index_select(0, idx).clone() for k, v in module.state_dict().items()}
