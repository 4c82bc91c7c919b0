"""Observation builders shared by both plants (the paper's Table I).

A plant's task exposes three parts of its measurements at every step:
``core`` (the Markov state without the target), ``frame`` (what a real sensor would measure:
joint angles for the arm, node positions for the octopus) and ``tail`` (the target, appended
to both observation types; empty when the target is fixed). The builders know nothing about
the plant:

- o_unrelated = [core, e_t, tail] with e_t white noise N(0, 1), fresh each step;
- o_redundant = [frame_t, ..., frame_{t-F+1}, a_{t-1}, ..., a_{t-A}, tail]; at episode start
  the frame history is filled with the first frame and the action history with zeros.

Every builder also takes a batch: parts with a leading dimension K (K episodes at once, as the
evaluator steps them) and, for o_unrelated, a sequence of K generators, one per row, or their
``RowsAhead`` (the same draws, taken in blocks). Row k then equals what the builder gives for
episode k alone.
"""

from __future__ import annotations

from typing import NamedTuple, Protocol

import numpy as np


class Parts(NamedTuple):
    core: np.ndarray
    frame: np.ndarray
    tail: np.ndarray


class ObservationBuilder(Protocol):
    dim: int

    def reset(self, parts: Parts, rng: np.random.Generator) -> np.ndarray: ...

    def step(self, parts: Parts, action: np.ndarray) -> np.ndarray: ...


class RowsAhead:
    """K generators of which only the observation noise draws, read ahead in blocks: ``next(n)``
    is (K, n), row k the next n standard normals of generator k. Numpy's ``standard_normal``
    fills a block in the order one draw per step consumes the stream, so the values are those
    of one ``standard_normal(n)`` per row and step (one array operation a step instead of K
    generator calls). Only for generators nothing else draws from while the batch runs; the
    stream's position past the last value used is not kept."""

    BLOCK = 250

    def __init__(self, gens):
        self.gens, self.buf, self.i = list(gens), None, 0

    def __len__(self) -> int:
        return len(self.gens)

    def next(self, n: int) -> np.ndarray:
        if self.buf is None or self.i == self.BLOCK:
            self.buf = np.stack([g.standard_normal((self.BLOCK, n)) for g in self.gens])
            self.i = 0
        self.i += 1
        return self.buf[:, self.i - 1]


class StateObservation:
    """[core, tail]: the internal state itself (the control "DDPG on the state")."""

    def __init__(self, core_dim: int, tail_dim: int):
        self.dim = core_dim + tail_dim

    def reset(self, parts: Parts, rng) -> np.ndarray:
        return np.concatenate((parts.core, parts.tail), axis=-1)

    def step(self, parts: Parts, action: np.ndarray) -> np.ndarray:
        return np.concatenate((parts.core, parts.tail), axis=-1)


class UnrelatedObservation:
    """[core, n_noise white-noise inputs, tail]: the full state plus task-unrelated inputs."""

    def __init__(self, core_dim: int, tail_dim: int, n_noise: int):
        self.core_dim, self.tail_dim, self.n_noise = core_dim, tail_dim, n_noise
        self.dim = core_dim + n_noise + tail_dim
        self._rng: np.random.Generator | list[np.random.Generator] | RowsAhead | None = None

    def _build(self, parts: Parts) -> np.ndarray:
        assert self._rng is not None, "reset() first"
        out = np.empty(parts.core.shape[:-1] + (self.dim,), dtype=np.float64)
        c, n = self.core_dim, self.n_noise
        out[..., :c] = parts.core
        if isinstance(self._rng, RowsAhead):  # a batch, its noise read ahead
            out[:, c : c + n] = self._rng.next(n)
        elif isinstance(self._rng, list):  # a batch: row k's noise from generator k
            for row, g in zip(out, self._rng):
                row[c : c + n] = g.standard_normal(n)
        else:
            out[c : c + n] = self._rng.standard_normal(n)
        out[..., c + n :] = parts.tail
        return out

    def reset(self, parts: Parts, rng) -> np.ndarray:
        """``rng``: one generator, or a sequence of K (or their ``RowsAhead``) for parts with a
        leading K."""
        self._rng = rng if isinstance(rng, (np.random.Generator, RowsAhead)) else list(rng)
        return self._build(parts)

    def step(self, parts: Parts, action: np.ndarray) -> np.ndarray:
        return self._build(parts)


class RedundantObservation:
    """A longer-than-needed history of measurements and actions, plus the tail."""

    def __init__(self, frame_dim: int, action_dim: int, tail_dim: int,
                 n_frames: int, n_actions: int, zero_pad: bool = False):
        self.zero_pad = zero_pad   # an episode's first frames: zeros, or the first one repeated
        self.frames = np.zeros((n_frames, frame_dim))    # (..., F, frame_dim), newest first
        self.actions = np.zeros((n_actions, action_dim))  # (..., A, action_dim)
        self.tail_dim = tail_dim
        self.dim = self.frames.size + self.actions.size + tail_dim

    def _build(self, parts: Parts) -> np.ndarray:
        lead = parts.tail.shape[:-1]
        return np.concatenate((self.frames.reshape(lead + (-1,)), self.actions.reshape(lead + (-1,)),
                               parts.tail), axis=-1)

    def reset(self, parts: Parts, rng) -> np.ndarray:
        f, a = self.frames.shape[-2:], self.actions.shape[-2:]
        lead = parts.frame.shape[:-1]
        self.frames = np.zeros(lead + f)
        self.frames[:] = 0.0 if self.zero_pad else parts.frame[..., None, :]
        self.frames[..., 0, :] = parts.frame
        self.actions = np.zeros(lead + a)
        return self._build(parts)

    def step(self, parts: Parts, action: np.ndarray) -> np.ndarray:
        self.frames[..., 1:, :] = self.frames[..., :-1, :]
        self.frames[..., 0, :] = parts.frame
        if self.actions.shape[-2]:
            self.actions[..., 1:, :] = self.actions[..., :-1, :]
            self.actions[..., 0, :] = action
        return self._build(parts)
