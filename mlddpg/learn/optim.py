"""Adam over a list of tensors, traceable by ``torch.compile`` as part of the learning step.

It computes what ``torch.optim.Adam`` computes (Kingma and Ba 2015; the paper trains every
network with Adam, Sec. IV): m <- b1 m + (1 - b1) g, v <- b2 v + (1 - b2) g^2,
w <- w - alpha / (1 - b1^t) * m / (sqrt(v) / sqrt(1 - b2^t) + eps). torch's own optimiser
breaks the compiled graph; this one is a handful of ``_foreach`` operations, so the whole
update (losses, gradients, Adam, soft updates) compiles into one graph.
tests/test_update.py checks it against ``torch.optim.Adam``.
"""

from __future__ import annotations

from collections.abc import Sequence

import torch

from mlddpg.learn.member_values import per_member

BETAS, EPS = (0.9, 0.999), 1e-8


class Adam:
    """Adam state (first and second moments, step count) for ``params``, updated in place."""

    def __init__(self, params: Sequence[torch.Tensor], lr: float | torch.Tensor):
        """``lr``: one rate, or one per member, (K,) float64 (``learn.member_values``)."""
        self.params, self.lr = list(params), lr
        self.m = [torch.zeros_like(p) for p in self.params]
        self.v = [torch.zeros_like(p) for p in self.params]
        self.t = torch.zeros(1, dtype=torch.float64)  # a tensor: no recompilation per step

    @torch.no_grad()
    def step(self, grads: Sequence[torch.Tensor]) -> None:
        b1, b2 = BETAS
        grads = list(grads)
        self.t.add_(1.0)
        torch._foreach_lerp_(self.m, grads, 1 - b1)
        torch._foreach_mul_(self.v, b2)
        torch._foreach_addcmul_(self.v, grads, grads, 1 - b2)
        denom = torch._foreach_sqrt(self.v)
        torch._foreach_div_(denom, torch.sqrt(1 - b2**self.t[0]))
        torch._foreach_add_(denom, EPS)
        scale = (1 - b1**self.t[0]) / -self.lr   # float64: 0-dim, or (K,) with a rate per member
        if scale.dim() > 0:   # one conversion to the weights' dtype, then a view per tensor
            scale = scale.to(self.params[0].dtype)
        torch._foreach_mul_(denom, scale if scale.dim() == 0 else      # w += m / denom
                            [per_member(scale, p) for p in self.params])
        torch._foreach_addcdiv_(self.params, self.m, denom)

    def state(self) -> dict:
        return {"m": [x.clone() for x in self.m], "v": [x.clone() for x in self.v],
                "t": self.t.clone()}

    def load_state(self, s: dict) -> None:
        for mine, saved in ((self.m, s["m"]), (self.v, s["v"])):
            for x, y in zip(mine, saved, strict=True):
                x.copy_(y)
        self.t.copy_(s["t"])
