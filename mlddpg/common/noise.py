"""Ornstein-Uhlenbeck exploration noise with an explicit generator (docs/plants.md).

Discrete form, one update per control step: x <- x + theta (mu - x) + sigma N(0, 1).
Its stationary variance is sigma^2 / (2 theta - theta^2), which tends to the continuous-time
value sigma^2 / (2 theta) for small theta.

Every plant's exploration is derived from its action range in one place (``for_range``): the
process sits at the range's centre and its stationary std is a fraction of the half range.
Each episode starts the process at its centre (``start="centre"``) or with a draw from its
stationary distribution (``start="stationary"``): for a slow process (the octopus's theta 0.05
mixes over ~20 steps of a 100-step episode) a centre start leaves the data's std below the
stationary one.
The paper's Sec. III-D scales the actions to unit std of the exploration data and penalises
them beyond 5, "the saturation limit at 5 times the standard deviation of the original
exploration policy": a fraction of 1/5 puts that limit on the actuator's.
"""

from __future__ import annotations

import numpy as np


def stationary_variance(theta: float, sigma: float) -> float:
    """Exact stationary variance of the discrete OU recursion above."""
    return sigma**2 / (2.0 * theta - theta**2)


def sigma_for_std(theta: float, std: float) -> float:
    """The sigma whose stationary std is ``std``: std * sqrt(2 theta - theta^2)."""
    return std * float(np.sqrt(2.0 * theta - theta**2))


START_MODES = ("centre", "stationary")


class OUNoise:
    """OU process of dimension ``dim``; ``reset`` puts it back at mu (``start="centre"``) or
    draws it from the stationary distribution N(mu, sigma^2 / (2 theta - theta^2))
    (``start="stationary"``, one standard normal per dimension from ``rng``)."""

    def __init__(self, dim: int, theta: float, sigma: float, rng: np.random.Generator,
                 mu: float = 0.0, start: str = "centre"):
        if start not in START_MODES:
            raise ValueError(f"start must be one of {START_MODES}, got {start!r}")
        self.dim, self.theta, self.sigma, self.mu, self.start = dim, theta, sigma, mu, start
        self.rng = rng
        self.x = np.full(dim, mu, dtype=np.float64)

    def reset(self) -> np.ndarray:
        self.x[:] = self.mu
        if self.start == "stationary":
            std = np.sqrt(stationary_variance(self.theta, 1.0)) * self.sigma
            self.x += std * self.rng.standard_normal(self.dim)
        return self.x.copy()

    def sample(self) -> np.ndarray:
        self.x += self.theta * (self.mu - self.x) + self.sigma * self.rng.standard_normal(self.dim)
        return self.x.copy()


def centre_half(low, high, dim: int) -> tuple[np.ndarray, np.ndarray]:
    """(centre, half width) per dimension of the action range [low, high]."""
    low, high = np.broadcast_to(np.asarray(low, float), (dim,)), \
        np.broadcast_to(np.asarray(high, float), (dim,))
    half = (high - low) / 2
    return low + half, half


def for_range(low, high, theta: float, std_fraction: float, rng: np.random.Generator,
              dim: int, mu=None, start: str = "centre") -> OUNoise:
    """OU exploration for actions in [low, high]: stationary std ``std_fraction`` of the half
    range (per dimension where the range is per dimension), around the range's centre (or
    ``mu``: 0 for noise added to a policy's command), each episode starting as ``start``."""
    centre, half = centre_half(low, high, dim)
    return OUNoise(dim, theta, sigma_for_std(theta, std_fraction) * half, rng,
                   mu=centre if mu is None else mu, start=start)
