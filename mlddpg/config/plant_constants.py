"""The plants' constants (params.yaml sections ``arm2`` and ``octopus``): docs/plants.md
gives every value with its provenance."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

from mlddpg.common.errors import ConfigError, DataError
from mlddpg.common.noise import START_MODES, sigma_for_std
from mlddpg.common.schema import OMIT_DEFAULT, positive


@dataclass(frozen=True)
class OUConfig:
    """Ornstein-Uhlenbeck exploration, per control step: x <- x + theta (mu - x) + sigma N(0, 1),
    derived from the plant's action range (``common.noise.for_range``): mu at the range's centre,
    stationary std ``std_fraction`` of the half range. 1/5 puts the actuator's limit at 5 std
    of the exploration data, where the paper's Sec. III-D puts the saturation limit.
    ``start``: each episode's first value, the centre or a draw from the stationary
    distribution (records without it started at the centre)."""

    theta: float
    std_fraction: float = 0.2
    start: str = field(default="centre", metadata={OMIT_DEFAULT: True})

    def __post_init__(self) -> None:
        if not 0 < self.theta <= 1:
            raise ConfigError(f"ou.theta must be in (0, 1], got {self.theta!r}")
        positive("ou", std_fraction=self.std_fraction)
        if self.start not in START_MODES:
            raise ConfigError(f"ou.start must be one of {', '.join(START_MODES)}, got {self.start!r}")


def upgrade_recorded(cls: type, raw: dict) -> dict:
    """A plant's constants as ERDs, runs and policies recorded them before the exploration was
    derived from the action range (ou: theta, sigma, mu; gym: ou_theta, ou_std_fraction), in
    today's keys: the same process, its stationary std as a fraction of the half range. (A
    record without ``ou.start`` started each episode at the centre, the field's default, which
    records leave out: ``common.schema.OMIT_DEFAULT``.)"""
    raw = dict(raw)
    if "ou_theta" in raw or "ou_std_fraction" in raw:
        raw["ou"] = {"theta": raw.pop("ou_theta", 0.6), "std_fraction": raw.pop("ou_std_fraction", 0.2)}
    ou = raw.get("ou")
    if isinstance(ou, dict) and "sigma" in ou and hasattr(cls, "ACTION_RANGE"):
        lo, hi = cls.ACTION_RANGE
        theta, mu = float(ou["theta"]), float(ou.get("mu", 0.0))
        if abs(mu - (lo + hi) / 2) > 1e-12:
            raise DataError(f"recorded exploration OU around {mu}, not the centre of "
                            f"[{lo}, {hi}]: it has no std_fraction form")
        std = float(ou["sigma"]) / sigma_for_std(theta, 1.0)
        raw["ou"] = {"theta": theta, "std_fraction": std / ((hi - lo) / 2)}
    return raw


@dataclass(frozen=True)
class Arm2Config:
    """2-link arm, docs/plants.md#the-2-link-arm (every [ours] value of that table)."""

    ACTION_RANGE: ClassVar[tuple[float, float]] = (-1.0, 1.0)  # u, scaled motor voltage

    link_length: tuple[float, float] = (1.0, 1.0)
    link_mass: tuple[float, float] = (0.5, 0.5)
    gear: tuple[float, float] = (24.5, 12.25)
    damping: tuple[float, float] = (1.0, 0.5)
    gravity: float = 9.81
    control_dt: float = 0.02
    physics_dt: float = 0.002
    episode_seconds: float = 20.0
    reference_period: float = 3.0
    reference_angle_range: float = 0.5
    eval_reference_seed: int = 20160912
    # [ours] `mlddpg tune`'s validation targets, a sequence of their own (never the evaluation's)
    validation_reference_seed: int = field(default=20161213, metadata={OMIT_DEFAULT: True})
    initial_angle_range: float = 0.0
    velocity_weight: float = 0.05
    n_noise: int = 12
    angle_frames: int = 6
    action_frames: int = 5
    ou: OUConfig = field(default_factory=lambda: OUConfig(theta=0.6))

    def __post_init__(self) -> None:
        positive("arm2", gravity=self.gravity, control_dt=self.control_dt,
                  physics_dt=self.physics_dt, episode_seconds=self.episode_seconds,
                  reference_period=self.reference_period, n_noise=self.n_noise,
                  angle_frames=self.angle_frames, action_frames=self.action_frames)
        if self.validation_reference_seed == self.eval_reference_seed:
            raise ConfigError("arm2.validation_reference_seed must differ from eval_reference_seed "
                              "(validation never sees the evaluation's targets)")
        for name in ("link_length", "link_mass", "gear", "damping"):
            if any(v < 0 for v in getattr(self, name)) or (
                name != "damping" and any(v == 0 for v in getattr(self, name))
            ):
                raise ConfigError(f"arm2.{name} must be positive, got {getattr(self, name)!r}")
        ratio = self.control_dt / self.physics_dt
        if abs(ratio - round(ratio)) > 1e-9:
            raise ConfigError("arm2.control_dt must be a whole multiple of arm2.physics_dt")
        if self.velocity_weight < 0 or self.reference_angle_range < 0:
            raise ConfigError("arm2.velocity_weight and reference_angle_range must be >= 0")

    @property
    def substeps(self) -> int:
        return round(self.control_dt / self.physics_dt)

    @property
    def episode_steps(self) -> int:
        return round(self.episode_seconds / self.control_dt)

    @property
    def reference_steps(self) -> int:
        return round(self.reference_period / self.control_dt)


@dataclass(frozen=True)
class OctopusConfig:
    """Octopus arm, docs/plants.md#the-octopus-arm: the [ours] values (the simulator's found constants
    live in mlddpg/envs/octopus.py, in one block)."""

    ACTION_RANGE: ClassVar[tuple[float, float]] = (0.0, 1.0)  # muscle activations

    food: tuple[float, float] = (10.0, -1.0)
    episode_actions: int = 100   # data episodes (end earlier on touch)
    eval_actions: int = 50       # evaluation episodes from the straight arm at rest
    random_actions: int = 20     # generalisation test: this many random actions (2 s) first
    control_dt: float = 0.1      # [inferred] seconds one action stands for
    n_noise: int = 96            # [paper] white-noise inputs of o_unrelated
    frames: int = 4              # o_redundant: q_t .. q_{t-3}
    action_frames: int = 3       # o_redundant: a_{t-1} .. a_{t-3}
    ou: OUConfig = field(default_factory=lambda: OUConfig(theta=0.05, start="stationary"))

    def __post_init__(self) -> None:
        positive("octopus", episode_actions=self.episode_actions, eval_actions=self.eval_actions,
                  control_dt=self.control_dt, n_noise=self.n_noise, frames=self.frames)
        if self.random_actions < 0 or self.action_frames < 0:
            raise ConfigError("octopus.random_actions and octopus.action_frames must be >= 0")

    @property
    def episode_steps(self) -> int:
        return self.episode_actions


@dataclass(frozen=True)
class GymConfig:
    """Any Gymnasium env with Box actions and a flat Box observation (params.yaml ``gym``).

    ``id`` is the env id itself (set from ``--env``); the rest applies to every such env.
    Exploration: ``ou`` (OUConfig) around the centre of the action range, clipped to it.
    """

    id: str = ""
    noise_per_dim: int = 2          # o_unrelated: this many white-noise inputs per observation
                                    # dimension (the arm's 12 per 6 state dimensions)
    frames: int = 4                 # o_redundant: the last 4 observations ...
    action_frames: int = 3          # ... and the last 3 actions (the octopus's layout)
    ou: OUConfig = field(default_factory=lambda: OUConfig(theta=0.6))  # as on the arm
    eval_episodes: int = 5          # the curve's value averages this many episodes per seed
    eval_seed: int = 20160912       # episode e of every evaluation resets with eval_seed + e
    max_episode_steps: int = 0      # 0: the env's own time limit
    # [ours] `mlddpg tune`'s validation episode e resets with validation_seed + e (never an
    # evaluation's seed)
    validation_seed: int = field(default=21160912, metadata={OMIT_DEFAULT: True})

    def __post_init__(self) -> None:
        positive("gym", frames=self.frames, eval_episodes=self.eval_episodes)
        if abs(self.validation_seed - self.eval_seed) < self.eval_episodes:
            raise ConfigError(f"gym.validation_seed {self.validation_seed} shares reset seeds with the "
                              f"evaluation's ({self.eval_seed} .. {self.eval_seed + self.eval_episodes - 1})")
        if min(self.noise_per_dim, self.action_frames, self.max_episode_steps) < 0:
            raise ConfigError("gym.noise_per_dim, action_frames and max_episode_steps must be >= 0")
