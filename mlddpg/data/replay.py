"""Mini-batches from a fixed ERD for learning, one independent index stream per seed.

Actions are scaled to zero mean and unit standard deviation of the exploration data (the
paper's Sec. III-D), using the statistics of the ERD prefix that is learned from.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import torch

from mlddpg.data.erd import ERD


def as_f32(x) -> torch.Tensor:
    """A float32 tensor of an array (a contiguous copy where it has to be)."""
    return torch.from_numpy(np.ascontiguousarray(x, dtype=np.float32))


def uniform_indices(n: int, gens: Sequence[torch.Generator], batch_size: int) -> torch.Tensor:
    """(K, B) uniform indices into n transitions, row k drawn from seed k's own generator."""
    return torch.stack([torch.randint(n, (batch_size,), generator=g) for g in gens])


class Batch(NamedTuple):
    """One mini-batch per seed: every field has leading (K, B)."""

    obs: torch.Tensor
    action: torch.Tensor
    reward: torch.Tensor
    next_obs: torch.Tensor
    terminal: torch.Tensor   # 1.0 where the episode terminated (not where it was cut)


class FixedData:
    """What a trainer's data source does between steps when it is a fixed ERD: nothing (it does
    not grow, keeps no state, and the ERD stays where it is)."""

    def advance(self, learner, step: int) -> None:
        """A fixed ERD does not grow."""

    def save(self, out) -> None:
        """The ERD stays where it is."""

    def state(self) -> dict:
        return {}

    def load_state(self, state: dict) -> None:
        pass


@dataclass(frozen=True)
class Transitions(FixedData):
    obs: torch.Tensor        # (N, n) float32
    action: torch.Tensor     # (N, p) float32, scaled
    reward: torch.Tensor     # (N,)
    next_obs: torch.Tensor   # (N, n)
    terminal: torch.Tensor   # (N,) 1.0 where the episode terminated (not truncated)
    action_mean: np.ndarray
    action_std: np.ndarray
    episode: torch.Tensor | None = None  # (N,) int64 episode index, where the data have one

    @classmethod
    def from_erd(cls, erd: ERD, obs_type: str,
                 scaling: tuple[np.ndarray, np.ndarray] | None = None) -> Transitions:
        """``scaling``: (mean, std) of another prefix to scale the actions with (default the
        ERD's own)."""
        o, o2 = erd.obs(obs_type)
        mean, std = scaling if scaling is not None else (erd.action_mean, erd.action_std)
        a = (erd.arrays["action"] - mean) / std
        return cls(as_f32(o), as_f32(a), as_f32(erd.arrays["reward"]), as_f32(o2),
                   as_f32(erd.arrays["terminated"]), mean, std,
                   torch.from_numpy(np.asarray(erd.arrays["episode"], dtype=np.int64)))

    def __len__(self) -> int:
        return len(self.reward)

    def indices(self, gens: Sequence[torch.Generator], batch_size: int) -> torch.Tensor:
        """(K, B) uniform indices, row k drawn from seed k's own generator."""
        return uniform_indices(len(self), gens, batch_size)

    def window_starts(self, horizon: int) -> torch.Tensor:
        """The rows t whose next ``horizon`` transitions t .. t + horizon - 1 lie in one
        episode (a window never crosses an episode boundary)."""
        if self.episode is None:
            raise ValueError("these transitions carry no episode index")
        n = len(self) - horizon + 1
        if n <= 0:
            return torch.zeros(0, dtype=torch.long)
        return torch.nonzero(self.episode[:n] == self.episode[horizon - 1:]).squeeze(1)

    def windows(self, horizon: int) -> torch.Tensor:
        """(W, horizon) rows of every window of ``horizon`` transitions inside one episode."""
        return self.window_starts(horizon).unsqueeze(-1) + torch.arange(horizon)

    def action_dim(self) -> int:
        return self.action.shape[1]

    def sample(self, gens: Sequence[torch.Generator], batch_size: int) -> Batch:
        """A uniform mini-batch per seed (the trainer's ``Source``)."""
        return self.batch(self.indices(gens, batch_size))


    def batch(self, idx: torch.Tensor) -> Batch:
        """The transitions at ``idx`` (K, B), or windows of them at (K, B, H)."""
        return Batch(self.obs[idx], self.action[idx], self.reward[idx], self.next_obs[idx],
                     self.terminal[idx])


@dataclass(frozen=True)
class MemberPrefixes(FixedData):
    """Mini-batches for a batch of members, each learning from its own ERD prefix (a batched
    run's members, ``config.members``): member k draws its rows uniformly from the first
    ``sizes[k]`` transitions with its own generator, and its actions are scaled by its own
    prefix's statistics (the paper's Sec. III-D). Every prefix is the same rows of one ERD, so
    the observations, rewards and terminals are held once; the scaled actions once per distinct
    prefix. Member k's mini-batches are those a run on its prefix alone draws, bit for bit."""

    rows: Transitions            # the largest prefix (its observations serve every member)
    sizes: tuple[int, ...]       # (K,) each member's prefix
    scaled: torch.Tensor         # (G, N, p): the actions scaled by each distinct prefix's statistics
    group: torch.Tensor          # (K,) int64: member k's row of ``scaled``
    action_mean: np.ndarray      # (K, p) each member's prefix's action mean
    action_std: np.ndarray       # (K, p)

    @classmethod
    def from_erd(cls, erd: ERD, obs_type: str, sizes: Sequence[int]) -> MemberPrefixes:
        """Members of these prefix sizes of ``erd`` (each at most its size)."""
        distinct = sorted(set(sizes))
        whole = erd.prefix(max(distinct))
        rows = Transitions.from_erd(whole, obs_type)
        stats = {n: (whole.prefix(n).action_mean, whole.prefix(n).action_std) for n in distinct}
        raw = whole.arrays["action"]
        scaled = torch.stack([as_f32((raw - stats[n][0]) / stats[n][1]) for n in distinct])
        return cls(rows, tuple(int(n) for n in sizes), scaled,
                   torch.tensor([distinct.index(n) for n in sizes], dtype=torch.int64),
                   np.stack([stats[n][0] for n in sizes]), np.stack([stats[n][1] for n in sizes]))

    @property
    def obs(self) -> tuple[torch.Tensor, ...]:
        """Each member's prefix of observations (views of one tensor): its batch-norm
        statistics (``network.bn_init: data``, ``bn_placement: fixed``) come from its own."""
        return tuple(self.rows.obs[:n] for n in self.sizes)

    def action_dim(self) -> int:
        return self.rows.action_dim()

    def indices(self, gens: Sequence[torch.Generator], batch_size: int) -> torch.Tensor:
        """(K, B): row k uniform in member k's prefix, from its own generator."""
        return torch.stack([torch.randint(n, (batch_size,), generator=g)
                            for n, g in zip(self.sizes, gens, strict=True)])

    def sample(self, gens: Sequence[torch.Generator], batch_size: int) -> Batch:
        idx = self.indices(gens, batch_size)
        r = self.rows
        return Batch(r.obs[idx], self.scaled[self.group.unsqueeze(1), idx], r.reward[idx],
                     r.next_obs[idx], r.terminal[idx])

