"""K episodes of one task stepped together: what the evaluator rolls out (one per seed).

``SeedBatch`` is the generic form (a task and a builder per episode, stepped one by one); a
plant may provide a vectorised subclass (``arm2.TwoLinkArmBatch``) whose rows equal the
generic ones bit for bit.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


class SeedBatch:
    """Episode k runs ``tasks[k]`` observed through ``builders[k]``."""

    def __init__(self, tasks: Sequence, builders: Sequence):
        self.tasks, self.builders = list(tasks), list(builders)

    def reset(self, rngs: Sequence[np.random.Generator]) -> tuple[np.ndarray, np.ndarray]:
        """Reset every episode with its own generator; returns (obs (K, n), state (K, s))."""
        obs, state = [], []
        for task, b, rng in zip(self.tasks, self.builders, rngs):
            task.reset(rng)
            obs.append(b.reset(task.parts(), rng))
            state.append(task.state())
        return np.stack(obs), np.stack(state)

    def step(self, u: np.ndarray, rows: Sequence[int]) -> tuple[np.ndarray, ...]:
        """Apply u[k] to episode k for each k in ``rows`` (the ones still running).

        Returns, one row per entry of ``rows``: obs, reward, distance, state, terminated,
        truncated.
        """
        out = []
        for k in rows:
            task = self.tasks[k]
            r, terminated, truncated = task.step(u[k])
            obs = self.builders[k].step(task.parts(), u[k])
            out.append((obs, r, task.distance(), task.state(), terminated, truncated))
        obs, r, d, s, term, trunc = zip(*out)
        return (np.stack(obs), np.array(r), np.array(d), np.stack(s), np.array(term, bool),
                np.array(trunc, bool))
