"""Any Gymnasium env with Box actions and a flat Box observation, as a task (``task.Task``).

The env's own observation is the internal state s (and ``state``'s input); o_unrelated adds
``noise_per_dim`` white-noise inputs per dimension, o_redundant is the last ``frames``
observations and the last ``action_frames`` actions, zero-padded at an episode's start. An
evaluation runs ``eval_episodes`` episodes per seed from the reset seeds ``eval_seed + e``.
Plant-specific measures (the arm's tip distance) do not exist here: ``distance()`` is NaN.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from mlddpg.common.errors import ConfigError
from mlddpg.config.plant_constants import GymConfig
from mlddpg.config.plants import PLANTS
from mlddpg.envs.native_output import deduplicated
from mlddpg.envs.observations import (
    Parts,
    RedundantObservation,
    StateObservation,
    UnrelatedObservation,
)
from mlddpg.envs.task import ConfiguredExploration


def make_env(cfg: GymConfig) -> gym.Env:
    """``gym.make(cfg.id)``, checked: Box actions with finite bounds and a flat Box observation."""
    try:
        kwargs = {"max_episode_steps": cfg.max_episode_steps} if cfg.max_episode_steps else {}
        with deduplicated():      # MuJoCo's compiler warnings, once each
            env = gym.make(cfg.id, **kwargs)
    except gym.error.Error as exc:
        raise ConfigError(f"unknown env {cfg.id!r}: not a built-in plant ({', '.join(PLANTS)}) nor "
                          f"a usable Gymnasium id ({str(exc).splitlines()[0]})") from None
    except ImportError as exc:
        raise ConfigError(f"env {cfg.id!r} needs a package that is not installed: {exc}") from None
    a, o = env.action_space, env.observation_space
    if not isinstance(a, gym.spaces.Box) or not np.isfinite(a.low).all() or not np.isfinite(a.high).all():
        env.close()
        raise ConfigError(f"env {cfg.id!r} has action space {a}; mlddpg needs bounded Box actions")
    if not isinstance(o, gym.spaces.Box) or len(o.shape) != 1:
        env.close()
        raise ConfigError(f"env {cfg.id!r} has observation space {type(o).__name__} {o.shape}; "
                          "mlddpg needs a flat Box observation")
    return env


class GymTask(ConfiguredExploration):
    """One episode at a time of a Gymnasium env (``reference`` "train": reset seeds drawn from
    the collection's stream; "eval": the fixed reset seed ``eval_seed + episode``; "validation":
    ``validation_seed + episode``, disjoint from the evaluation's)."""

    tail_dim = 0

    def __init__(self, cfg: GymConfig, reference: str = "train", episode: int = 0):
        if reference not in ("train", "eval", "validation"):
            raise ConfigError(f"unknown reference {reference!r}; choose train, eval or validation")
        self.cfg, self.reference, self.episode = cfg, reference, episode
        self.env = make_env(cfg)
        space = self.env.action_space
        self.action_low = space.low.astype(np.float64)
        self.action_high = space.high.astype(np.float64)
        self.action_dim, self.state_dim = space.shape[0], self.env.observation_space.shape[0]
        self.episode_steps = int(self.env.spec.max_episode_steps or 1000)
        self._obs, self._t = np.zeros(self.state_dim), 0

    @property
    def control_dt(self) -> float:
        return float(getattr(self.env.unwrapped, "dt", 1.0))

    @property
    def rest_action(self) -> np.ndarray:
        """The do-nothing baseline: the centre of the action range."""
        return (self.action_low + self.action_high) / 2

    def reset(self, rng: np.random.Generator) -> None:
        fixed = {"eval": self.cfg.eval_seed, "validation": self.cfg.validation_seed}
        seed = fixed[self.reference] + self.episode if self.reference in fixed else \
            int(rng.integers(2**31 - 1))
        obs, _ = self.env.reset(seed=seed)
        self._obs, self._t = np.asarray(obs, dtype=np.float64), 0

    def step(self, u: np.ndarray) -> tuple[float, bool, bool]:
        """One env step; an episode also ends at ``episode_steps`` (an env without a time limit
        of its own gets 1,000)."""
        obs, r, terminated, truncated, _ = self.env.step(u.astype(self.env.action_space.dtype))
        self._obs, self._t = np.asarray(obs, dtype=np.float64), self._t + 1
        return float(r), bool(terminated), bool(truncated) or self._t >= self.episode_steps

    def parts(self) -> Parts:
        return Parts(self._obs.copy(), self._obs.copy(), np.zeros(0))

    def state(self) -> np.ndarray:
        return self._obs.copy()

    def distance(self) -> float:
        return float("nan")

    def series(self, states: np.ndarray) -> dict[str, tuple[list[str], np.ndarray]]:
        return {"observation": ([f"o_{i + 1}" for i in range(states.shape[1])], states)}

    def drawing(self, states: np.ndarray) -> None:
        return None


def make_task(cfg: GymConfig, reference: str = "train", episode: int = 0) -> GymTask:
    return GymTask(cfg, reference, episode)


def make_builders(cfg: GymConfig) -> dict:
    """The three observation types from the env's spaces."""
    env = make_env(cfg)
    n, p = env.observation_space.shape[0], env.action_space.shape[0]
    env.close()
    return {"unrelated": UnrelatedObservation(n, 0, cfg.noise_per_dim * n),
            "redundant": RedundantObservation(n, p, 0, cfg.frames, cfg.action_frames, zero_pad=True),
            "state": StateObservation(n, 0)}
