"""The fused engine: ``ddpg.learning_step``'s update with hand-written gradients.

Same maths as ddpg.py (PAPER.md sections 2-4: critic TD loss + (lambda_c / 2) sum ||W||^2,
actor loss -Q + lambda_a * saturation penalty with the critic's running statistics left alone,
Adam, soft updates of weights and batch-norm statistics), computed without autograd:

- every network's parameters and buffers are views into ONE flat tensor, the modules keep
  working (evaluation, state dicts) because their parameters are re-pointed at those views;
- gradients are written by hand with batched matrix products straight into one flat gradient
  buffer; Adam is a few vector operations on it; a soft update is one ``lerp_`` per network;
- actor and critic share the batch statistics of o; an ML-DDPG layer 1 (frozen, identical in
  all four networks) is computed once per o and once per o';
- ``compile=True`` hands the whole update to ``torch.compile`` as one graph.

tests/test_fused.py checks it against the autograd engine to float tolerance.
"""

from __future__ import annotations

import math

import torch

from mlddpg.config import TrainConfig
from mlddpg.errors import ConfigError

BN_EPS = 1e-5
BETAS, ADAM_EPS = (0.9, 0.999), 1e-8


class FlatNet:
    """One network in one flat tensor: [trainable parameters | frozen parameters | buffers].

    ``layout``: the online network whose trainable/frozen split a target network shares, so
    that a soft update is a single lerp over matching offsets.
    """

    def __init__(self, module: torch.nn.Module, layout: torch.nn.Module | None = None):
        trainable = {n: p.requires_grad for n, p in (layout or module).named_parameters()}
        params = list(module.named_parameters())
        items = ([(n, p) for n, p in params if trainable[n]] + [(n, p) for n, p in params if not trainable[n]]
                 + list(module.named_buffers()))
        self.n_train = sum(p.numel() for n, p in params if trainable[n])
        self.flat = torch.empty(sum(p.numel() for _, p in items))
        self.grad = torch.zeros(self.n_train)
        self.v: dict[str, torch.Tensor] = {}
        self.g: dict[str, torch.Tensor] = {}
        off = 0
        for name, t in items:
            view = self.flat[off : off + t.numel()].view(t.shape)
            view.copy_(t.detach())
            self.v[name] = view
            if off < self.n_train:
                self.g[name] = self.grad[off : off + t.numel()].view(t.shape)
            off += t.numel()
            owner, _, leaf = name.rpartition(".")
            sub = module.get_submodule(owner)
            if isinstance(t, torch.nn.Parameter):
                t.data = view             # the module now reads and writes the flat buffer
            else:
                sub._buffers[leaf] = view
        self.trainable = self.flat[: self.n_train]
        self.m, self.m2 = torch.zeros(self.n_train), torch.zeros(self.n_train)
        self.t = 0
        self.coef = torch.ones(2)         # (1 - b1^t, sqrt(1 - b2^t)), set outside the graph

    def next_step(self) -> None:
        """Adam's bias corrections for the coming step, in float64, outside any compiled graph."""
        self.t += 1
        b1, b2 = BETAS
        self.coef.copy_(torch.tensor([1 - b1**self.t, math.sqrt(1 - b2**self.t)]))

    def adam(self, lr: float) -> None:
        """p <- p - lr m_hat / (sqrt(v_hat) + eps) on the flat buffers (Kingma & Ba)."""
        b1, b2 = BETAS
        g = self.grad
        self.m.lerp_(g, 1 - b1)
        self.m2.mul_(b2).addcmul_(g, g, value=1 - b2)
        denom = (self.m2.sqrt() / self.coef[1]).add_(ADAM_EPS) * (self.coef[0] / lr)
        self.trainable.addcdiv_(self.m, denom, value=-1.0)

    def state(self) -> dict:
        return {"m": self.m, "m2": self.m2, "t": self.t}

    def load_state(self, s: dict) -> None:
        self.m.copy_(s["m"])
        self.m2.copy_(s["m2"])
        self.t = int(s["t"])


def _lin(x, p, name):
    return torch.baddbmm(p[name + ".bias"], x, p[name + ".weight"])


def _bn_eval(x, p):
    return ((x - p["state.norm.running_mean"]) * torch.rsqrt(p["state.norm.running_var"] + BN_EPS)
            * p["state.norm.weight"] + p["state.norm.bias"])


def _head1(h, p, name):  # (K, B, H) -> (K, B), the critic's output layer
    return (h * p[name + ".weight"].transpose(1, 2)).sum(-1) + p[name + ".bias"].view(-1, 1)


class FusedEngine:
    """Drives a ``ddpg.Learner``'s four networks through the fused update."""

    def __init__(self, learner, cfg: TrainConfig, compile: bool = False):
        norm = learner.actor.state.norm
        if norm is None:
            raise ConfigError(f"train.engine {cfg.engine} implements layer 1 with batch "
                              "normalisation; with network.batch_norm false use engine autograd")
        self.A, self.C = FlatNet(learner.actor), FlatNet(learner.critic)
        self.At = FlatNet(learner.actor_target, learner.actor)
        self.Ct = FlatNet(learner.critic_target, learner.critic)
        self.cfg, self.momentum = cfg, norm.momentum
        self.hidden = learner.actor.hidden.weight.shape[-1]
        self.frozen = learner.actor.state.frozen
        self._run = self._graph
        if compile:
            import torch._inductor.config as inductor

            inductor.compile_threads = 1  # its worker processes would compete with training
            self._run = torch.compile(self._graph, fullgraph=True)

    def state(self) -> dict:
        return {k: x.state() for k, x in (("actor", self.A), ("critic", self.C))}

    def load_state(self, s: dict) -> None:
        self.A.load_state(s["actor"])
        self.C.load_state(s["critic"])

    def step(self, batch) -> tuple[torch.Tensor, torch.Tensor]:
        self.A.next_step()
        self.C.next_step()
        return self._run(batch)

    def _layer1_bwd(self, x: FlatNet, xhat, dpre, l2: float) -> None:
        """Gradients of layer 1 (batch-norm affine, then linear) from dL/d(pre-activation)."""
        p, g = x.v, x.g
        torch.sum(dpre, 1, keepdim=True, out=g["state.linear.bias"])
        gx = torch.bmm(xhat.transpose(1, 2), dpre)                        # (K, n, H)
        w, gamma, beta = p["state.linear.weight"], p["state.norm.weight"], p["state.norm.bias"]
        db = g["state.linear.bias"]
        dw = torch.addcmul(gx * gamma.transpose(1, 2), beta.transpose(1, 2), db)
        if l2:
            dw = dw + l2 * w
        g["state.linear.weight"].copy_(dw)
        g["state.norm.weight"].copy_((w * gx).sum(-1).unsqueeze(1))
        g["state.norm.bias"].copy_(torch.bmm(w, db.transpose(1, 2)).transpose(1, 2))

    @torch.no_grad()
    def _graph(self, batch):
        cfg, hid, frozen = self.cfg, self.hidden, self.frozen
        o, a, r, o2, terminal = batch
        k, b, _ = o.shape
        A, C, At, Ct = self.A.v, self.C.v, self.At.v, self.Ct.v
        l2, relu = cfg.critic_l2, torch.relu

        # target y = r + gamma (1 - terminal) Q'(o', pi'(o')), targets in evaluation mode
        if frozen:
            s2 = relu(_lin(_bn_eval(o2, A), A, "state.linear"))
            h = s2
        else:
            h = relu(_lin(_bn_eval(o2, At), At, "state.linear"))
        pi2 = _lin(relu(_lin(h, At, "hidden")), At, "out")
        if not frozen:
            s2 = relu(_lin(_bn_eval(o2, Ct), Ct, "state.linear"))
        q2 = _head1(relu(_lin(torch.cat((s2, pi2), -1), Ct, "hidden")), Ct, "out")
        y = torch.addcmul(r, 1.0 - terminal, q2, value=cfg.gamma)

        # batch statistics of o, shared by actor and critic (training-mode batch norm)
        if frozen:
            s, xhat = relu(_lin(_bn_eval(o, A), A, "state.linear")), None
        else:
            mean = o.mean(1, keepdim=True)
            var = (o - mean).square().mean(1, keepdim=True)
            xhat = (o - mean) * torch.rsqrt(var + BN_EPS)
            for p in (C, A):
                p["state.norm.running_mean"].lerp_(mean, self.momentum)
                p["state.norm.running_var"].lerp_(var * b / max(b - 1, 1), self.momentum)

        # the actor's forward pass reads actor parameters only: do it before the critic update
        a1 = s if frozen else relu(_lin(xhat * A["state.norm.weight"] + A["state.norm.bias"], A,
                                         "state.linear"))
        a2 = relu(_lin(a1, A, "hidden"))
        pi = _lin(a2, A, "out")

        # critic: loss and gradients
        if not frozen:
            s = relu(_lin(xhat * C["state.norm.weight"] + C["state.norm.bias"], C, "state.linear"))
        sa = torch.cat((s, a), -1)
        h = relu(_lin(sa, C, "hidden"))
        err = y - _head1(h, C, "out")
        weights = [C["hidden.weight"], C["out.weight"]] + ([] if frozen else [C["state.linear.weight"]])
        closs = err.square().mean(-1) + 0.5 * l2 * sum(w.square().sum((1, 2)) for w in weights)
        g = self.C.g
        dq = err * (-2.0 / b)
        g["out.weight"].copy_((h * dq.unsqueeze(-1)).sum(1).unsqueeze(-1) + l2 * C["out.weight"])
        g["out.bias"].copy_(dq.sum(1).view(k, 1, 1))
        dpre = torch.where(h > 0, dq.unsqueeze(-1) * C["out.weight"].transpose(1, 2), 0.0)
        g["hidden.weight"].copy_(torch.baddbmm(C["hidden.weight"], sa.transpose(1, 2), dpre, beta=l2))
        g["hidden.bias"].copy_(dpre.sum(1, keepdim=True))
        if not frozen:
            dpre1 = torch.where(s > 0, torch.bmm(dpre, C["hidden.weight"][:, :hid].transpose(1, 2)), 0.0)
            self._layer1_bwd(self.C, xhat, dpre1, l2)
        self.C.adam(cfg.critic_lr)

        # actor through the updated critic (batch statistics, running statistics untouched)
        if not frozen:
            s = relu(_lin(xhat * C["state.norm.weight"] + C["state.norm.bias"], C, "state.linear"))
        h = relu(_lin(torch.cat((s, pi), -1), C, "hidden"))
        q = _head1(h, C, "out")
        bound, wsat = cfg.saturation_bound, cfg.saturation_weight
        up, lo = relu(pi - bound), relu(-pi - bound)
        aloss = (-q + wsat * (up + lo).square().sum(-1)).mean(-1)
        g = self.A.g
        dh = torch.where(h > 0, C["out.weight"].transpose(1, 2) * (-1.0 / b), 0.0)
        dpi = torch.bmm(dh, C["hidden.weight"][:, hid:].transpose(1, 2)) + (up - lo) * (2.0 * wsat / b)
        g["out.weight"].copy_(torch.bmm(a2.transpose(1, 2), dpi))
        g["out.bias"].copy_(dpi.sum(1, keepdim=True))
        dpre = torch.where(a2 > 0, torch.bmm(dpi, A["out.weight"].transpose(1, 2)), 0.0)
        g["hidden.weight"].copy_(torch.bmm(a1.transpose(1, 2), dpre))
        g["hidden.bias"].copy_(dpre.sum(1, keepdim=True))
        if not frozen:
            dpre1 = torch.where(a1 > 0, torch.bmm(dpre, A["hidden.weight"].transpose(1, 2)), 0.0)
            self._layer1_bwd(self.A, xhat, dpre1, 0.0)
        self.A.adam(cfg.actor_lr)

        self.At.flat.lerp_(self.A.flat, cfg.tau)
        self.Ct.flat.lerp_(self.C.flat, cfg.tau)
        return closs, aloss
