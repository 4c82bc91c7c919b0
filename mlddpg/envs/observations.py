"""Observation builders shared by both plants (PAPER.md section 5, Table I).

A plant's task exposes three parts of its measurements at every step:
``core`` (the Markov state without the target), ``frame`` (what a real sensor would measure:
joint angles for the arm, node positions for the octopus) and ``tail`` (the target, appended
to both observation types; empty when the target is fixed). The builders know nothing about
the plant:

- o_unrelated = [core, e_t, tail] with e_t white noise N(0, 1), fresh each step;
- o_redundant = [frame_t, ..., frame_{t-F+1}, a_{t-1}, ..., a_{t-A}, tail]; at episode start
  the frame history is filled with the first frame and the action history with zeros.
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


class StateObservation:
    """[core, tail]: the internal state itself (the control "DDPG on the state")."""

    def __init__(self, core_dim: int, tail_dim: int):
        self.dim = core_dim + tail_dim

    def reset(self, parts: Parts, rng: np.random.Generator) -> np.ndarray:
        return np.concatenate((parts.core, parts.tail))

    def step(self, parts: Parts, action: np.ndarray) -> np.ndarray:
        return np.concatenate((parts.core, parts.tail))


class UnrelatedObservation:
    """[core, n_noise white-noise inputs, tail]: the full state plus task-unrelated inputs."""

    def __init__(self, core_dim: int, tail_dim: int, n_noise: int):
        self.core_dim, self.tail_dim, self.n_noise = core_dim, tail_dim, n_noise
        self.dim = core_dim + n_noise + tail_dim
        self._rng: np.random.Generator | None = None

    def _build(self, parts: Parts) -> np.ndarray:
        assert self._rng is not None, "reset() first"
        out = np.empty(self.dim, dtype=np.float64)
        c = self.core_dim
        out[:c] = parts.core
        out[c : c + self.n_noise] = self._rng.standard_normal(self.n_noise)
        out[c + self.n_noise :] = parts.tail
        return out

    def reset(self, parts: Parts, rng: np.random.Generator) -> np.ndarray:
        self._rng = rng
        return self._build(parts)

    def step(self, parts: Parts, action: np.ndarray) -> np.ndarray:
        return self._build(parts)


class RedundantObservation:
    """A longer-than-needed history of measurements and actions, plus the tail."""

    def __init__(self, frame_dim: int, action_dim: int, tail_dim: int,
                 n_frames: int, n_actions: int):
        self.frames = np.zeros((n_frames, frame_dim))
        self.actions = np.zeros((n_actions, action_dim))
        self.tail_dim = tail_dim
        self.dim = self.frames.size + self.actions.size + tail_dim

    def _build(self, parts: Parts) -> np.ndarray:
        return np.concatenate((self.frames.ravel(), self.actions.ravel(), parts.tail))

    def reset(self, parts: Parts, rng: np.random.Generator) -> np.ndarray:
        self.frames[:] = parts.frame
        self.actions[:] = 0.0
        return self._build(parts)

    def step(self, parts: Parts, action: np.ndarray) -> np.ndarray:
        self.frames[1:] = self.frames[:-1]
        self.frames[0] = parts.frame
        if len(self.actions):
            self.actions[1:] = self.actions[:-1]
            self.actions[0] = action
        return self._build(parts)
