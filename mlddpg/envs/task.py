"""The interface every plant's task implements (plant + target + reward, no observation model).

The ERD collector, the evaluator, the recording and the figures use exactly these members;
an observation builder (``observations.ObservationBuilder``) turns ``parts()`` into the
network's input.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from mlddpg.common.noise import OUNoise, for_range
from mlddpg.envs.observations import Parts


class Task(Protocol):
    state_dim: int            # the internal state s (what ``state()`` returns)
    action_dim: int
    episode_steps: int        # the time limit of one episode, in control steps
    action_low: float | np.ndarray
    action_high: float | np.ndarray

    @property
    def control_dt(self) -> float:
        """Seconds one action stands for."""

    @property
    def rest_action(self) -> np.ndarray:
        """The do-nothing baseline's action (the zero-action return)."""

    def exploration(self, rng: np.random.Generator):
        """The OU exploration policy of an ERD collection (``common.noise.OUNoise``)."""

    def reset(self, rng: np.random.Generator) -> None:
        """Start an episode; ``rng`` draws whatever the task randomises (references, start)."""

    def step(self, u: np.ndarray) -> tuple[float, bool, bool]:
        """Apply u for one control period: (reward, terminated, truncated)."""

    def parts(self) -> Parts:
        """What the observation builders read."""

    def state(self) -> np.ndarray:
        """The internal state s."""

    def distance(self) -> float:
        """The distance to the target after the last reset or step (the report's tip distance)."""

    def series(self, states: np.ndarray) -> dict[str, tuple[list[str], np.ndarray]]:
        """Plots of a state trajectory (T, s): entity -> (names, (T, n))."""

    def drawing(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """The plant as polylines (T, m, 2) and the target point (T, 2), for the recording;
        None where the plant has no drawing (the recording then shows its time series only)."""


class ConfiguredExploration:
    """``exploration`` (and a no-input ``rest_action``) for a task whose constants hold their
    OU parameters (``cfg.ou``): the arm, the octopus and every Gymnasium env."""

    def exploration(self, rng: np.random.Generator) -> OUNoise:
        """The collection's OU exploration from the action range (params ``ou``,
        docs/plants.md#exploration)."""
        ou = self.cfg.ou
        return for_range(self.action_low, self.action_high, ou.theta, ou.std_fraction, rng,
                         self.action_dim, start=ou.start)

    @property
    def rest_action(self) -> np.ndarray:
        """The do-nothing baseline: no input."""
        return np.zeros(self.action_dim)
