"""The hyperparameters each member of a batch has its own value of, broadcast over the member
axis (the leading axis of every batched network tensor) in the losses, Adam and the soft
updates. A batch whose members all take the same values holds them as numbers: it computes
exactly what a run of those seeds computes (``mlddpg train --seeds``), eager and compiled. A
batch whose members differ holds every value as a (K,) tensor, which a compiled step reads as an
input: changing a member's value then never recompiles it (tests/test_member_values.py)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import torch

from mlddpg.config.learners import TD3BCConfig, TD3Config
from mlddpg.config.params import TrainConfig

Value = float | torch.Tensor   # a number (every member alike) or (K,) (one per member)


class MemberValues(NamedTuple):
    actor_lr: Value           # (K,) float64: Adam's step factor is computed in float64
    critic_lr: Value          # (K,) float64
    tau: Value                # the soft updates' rate
    critic_l2: Value          # lambda_c
    saturation_weight: Value  # lambda_a
    target_noise: Value       # TD3's sigma
    noise_clip: Value         # TD3's c
    alpha: Value              # TD3+BC's alpha


def _row(t: TrainConfig, d: TD3Config, b: TD3BCConfig) -> tuple[float, ...]:
    return (t.actor_lr, t.critic_lr, t.tau, t.critic_l2, t.saturation_weight, d.target_noise,
            d.noise_clip, b.alpha)


def member_values(settings: Sequence[tuple[TrainConfig, TD3Config, TD3BCConfig]]) -> MemberValues:
    """The values of K members, each given by its (train, td3, td3bc) settings: numbers where
    every member has the same, else one (K,) tensor per value."""
    rows = [_row(*s) for s in settings]
    if all(r == rows[0] for r in rows):
        return MemberValues(*rows[0])
    cols = list(zip(*rows))
    return MemberValues(*[torch.tensor(c, dtype=torch.float64 if i < 2 else torch.float32)
                          for i, c in enumerate(cols)])


def uniform(k: int, cfg: TrainConfig, td3: TD3Config | None = None,
            td3bc: TD3BCConfig | None = None) -> MemberValues:
    """K members that all take these settings' values."""
    return member_values([(cfg, td3 or TD3Config(), td3bc or TD3BCConfig())] * k)


def per_member(value: torch.Tensor | float, like: torch.Tensor) -> torch.Tensor | float:
    """``value`` (K,) shaped to broadcast against ``like`` (K, ...); a number as it is."""
    if not isinstance(value, torch.Tensor):
        return value
    return value.view(-1, *([1] * (like.dim() - 1)))
