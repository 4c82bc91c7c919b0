"""The truth FQE is checked against, on the same quantity: a policy's mean discounted return
over rollouts started as the data's episodes start (the plant's training reset and, on the arm,
its training reference rule), not the fixed evaluation reference of the learning curve.

Rollout e of every member draws its start and references from the member seed's stream
"fqe-truth/e", so every policy meets the same starts (common random numbers: differences
between policies are not noise of the starts).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from mlddpg.common.seeding import numpy_rng
from mlddpg.config.params import Params
from mlddpg.evaluate.rollout import Evaluator
from mlddpg.learn.nets import Actor


class _TrainingStarts(Evaluator):
    """The evaluator's batched greedy rollouts from the training reset, rollout ``repeat``'s
    own streams."""

    repeat = 0

    def _streams(self, name: str) -> list[np.random.Generator]:
        return [numpy_rng(s, f"fqe-truth/{self.repeat}/{name}") for s in self.seeds]


def true_values(env: str, params: Params, obs_type: str, policy: Actor, seeds: Sequence[int],
                action_mean, action_std, episodes: int, gamma: float) -> np.ndarray:
    """(members, episodes): sum_t gamma^t r_t of each member's greedy rollout ``e`` from the
    training reset; ``seeds`` the member seed of each slice of ``policy``'s seed axis."""
    ev = _TrainingStarts(env, params, obs_type, list(seeds), action_mean, action_std,
                         reference="train")
    out = np.zeros((len(seeds), episodes))
    for e in range(episodes):
        ev.repeat = e
        roll = ev.rollout(policy)
        disc = gamma ** np.arange(roll.reward.shape[1])
        out[:, e] = (roll.reward * roll.valid * disc).sum(1)
    return out
