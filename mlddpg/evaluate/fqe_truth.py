"""The truth FQE is checked against, on the same quantity: a policy's mean discounted return
over rollouts started as the data's episodes start (the plant's training reset and, on the arm,
its training reference rule), not the fixed evaluation reference of the learning curve.

Rollout e of every member draws its start and references from the member seed's stream
"fqe-truth/e", so every policy meets the same starts (common random numbers: differences
between policies are not noise of the starts).

A rollout runs past the episode's time limit, to ``horizon(gamma)`` steps (where gamma^t falls
below ``TAIL``) unless the episode terminates: FQE bootstraps through a time-limit cut, as the
learner does, so the value it estimates is that of the process that goes on. Where the data's
episodes are longer than that (the arm's 1,000 steps at gamma 0.99) nothing changes.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from mlddpg.common.seeding import numpy_rng
from mlddpg.config.params import Params
from mlddpg.envs.make import lasting
from mlddpg.evaluate.rollout import Evaluator
from mlddpg.learn.nets import Actor

TAIL = 1e-3  # a truth rollout runs until gamma^t < TAIL (the part of the value left out)


def horizon(gamma: float, tail: float = TAIL) -> int:
    """The first t with gamma^t < tail: floor(log tail / log gamma) + 1 (1 for gamma 0)."""
    return 1 if gamma <= 0 else int(math.floor(math.log(tail) / math.log(gamma))) + 1


class _TrainingStarts(Evaluator):
    """The evaluator's batched greedy rollouts from the training reset, rollout ``repeat``'s
    own streams."""

    repeat = 0

    def _streams(self, name: str) -> list[np.random.Generator]:
        return [numpy_rng(s, f"fqe-truth/{self.repeat}/{name}") for s in self.seeds]


def true_values(env: str, params: Params, obs_type: str, policy: Actor, seeds: Sequence[int],
                action_mean, action_std, episodes: int, gamma: float) -> np.ndarray:
    """(members, episodes): sum_t gamma^t r_t of each member's greedy rollout ``e`` from the
    training reset, at least ``horizon(gamma)`` steps long unless it terminates; ``seeds`` the
    member seed of each slice of ``policy``'s seed axis."""
    steps = horizon(gamma)
    ev = _TrainingStarts(env, lasting(params, env, steps), obs_type, list(seeds), action_mean,
                         action_std, reference="train")
    for task in ev.tasks:
        task.episode_steps = max(task.episode_steps, steps)
    out = np.zeros((len(seeds), episodes))
    for e in range(episodes):
        ev.repeat = e
        roll = ev.rollout(policy)
        disc = gamma ** np.arange(roll.reward.shape[1])
        out[:, e] = (roll.reward * roll.valid * disc).sum(1)
    return out
