"""params.yaml -> validated, frozen dataclasses, one per stage.

Every value tagged [ours] in BENCHMARKS.md and every setting of PAPER.md section 4 lives in
params.yaml; this module turns the YAML into typed objects and rejects unknown keys, wrong
types and out-of-range values with one clear line (``ConfigError``, exit code 2 in the CLI).
"""

from __future__ import annotations

import dataclasses
import types
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, get_args, get_origin

import yaml

from mlddpg.errors import ConfigError

ENVS = ("arm2", "octopus")
OBS_TYPES = ("unrelated", "redundant")      # stored in every ERD
INPUT_TYPES = (*OBS_TYPES, "state")          # what the networks may learn from ("state": a control)
ALGOS = ("ddpg", "mlddpg", "mlddpg-random")   # mlddpg-random: a frozen random layer 1 (a control)
DEFAULT_PARAMS = Path("params.yaml")


def _positive(where: str, **values: float) -> None:
    for name, value in values.items():
        if not value > 0:
            raise ConfigError(f"{where}.{name} must be > 0, got {value!r}")


@dataclass(frozen=True)
class OUConfig:
    """Ornstein-Uhlenbeck exploration, per control step: x <- x + theta (mu - x) + sigma N(0, 1)."""

    theta: float
    sigma: float
    mu: float = 0.0

    def __post_init__(self) -> None:
        if not 0 < self.theta <= 1:
            raise ConfigError(f"ou.theta must be in (0, 1], got {self.theta!r}")
        _positive("ou", sigma=self.sigma)


@dataclass(frozen=True)
class Arm2Config:
    """2-link arm, BENCHMARKS.md section 1 (every [ours] value of that table)."""

    link_length: tuple[float, float] = (1.0, 1.0)
    link_mass: tuple[float, float] = (0.5, 0.5)
    gear: tuple[float, float] = (15.0, 7.5)
    damping: tuple[float, float] = (1.0, 0.5)
    gravity: float = 9.81
    control_dt: float = 0.02
    physics_dt: float = 0.002
    episode_seconds: float = 20.0
    reference_period: float = 3.0
    reference_angle_range: float = 0.5
    eval_reference_seed: int = 20160912
    initial_angle_range: float = 0.0
    velocity_weight: float = 0.05
    n_noise: int = 12
    angle_frames: int = 6
    action_frames: int = 5
    ou: OUConfig = field(default_factory=lambda: OUConfig(theta=0.6, sigma=0.3))

    def __post_init__(self) -> None:
        _positive("arm2", gravity=self.gravity, control_dt=self.control_dt,
                  physics_dt=self.physics_dt, episode_seconds=self.episode_seconds,
                  reference_period=self.reference_period, n_noise=self.n_noise,
                  angle_frames=self.angle_frames, action_frames=self.action_frames)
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
    """Octopus arm, BENCHMARKS.md section 2: the [ours] values (the simulator's found constants
    live in mlddpg/envs/octopus.py, in one block)."""

    food: tuple[float, float] = (10.0, -1.0)
    episode_actions: int = 100   # data episodes (end earlier on touch)
    eval_actions: int = 50       # evaluation episodes from the straight arm at rest
    random_actions: int = 20     # generalisation test: this many random actions (2 s) first
    control_dt: float = 0.1      # [inferred] seconds one action stands for
    n_noise: int = 96            # [paper] white-noise inputs of o_unrelated
    frames: int = 4              # o_redundant: q_t .. q_{t-3}
    action_frames: int = 3       # o_redundant: a_{t-1} .. a_{t-3}
    ou: OUConfig = field(default_factory=lambda: OUConfig(theta=0.05, sigma=0.15, mu=0.5))

    def __post_init__(self) -> None:
        _positive("octopus", episode_actions=self.episode_actions, eval_actions=self.eval_actions,
                  control_dt=self.control_dt, n_noise=self.n_noise, frames=self.frames)
        if self.random_actions < 0 or self.action_frames < 0:
            raise ConfigError("octopus.random_actions and octopus.action_frames must be >= 0")

    @property
    def episode_steps(self) -> int:
        return self.episode_actions


@dataclass(frozen=True)
class CollectConfig:
    """`mlddpg collect`: which plant, how many transitions, which seed, where."""

    env: Literal["arm2", "octopus"] = "arm2"
    size: int = 90000
    seed: int = 0
    out: str = "data/erd/{env}-s{seed}.npz"

    def __post_init__(self) -> None:
        if self.size <= 0:
            raise ConfigError(f"collect.size must be > 0, got {self.size}")


@dataclass(frozen=True)
class NetworkConfig:
    """PAPER.md section 3-4: hidden width 100 everywhere; ReLU and batch-norm placement [ours]."""

    hidden: int = 100
    batch_norm: bool = True      # on the observation input, part of layer 1
    bn_momentum: float = 0.01    # running statistics: stat <- (1 - m) stat + m batch_stat

    def __post_init__(self) -> None:
        _positive("network", hidden=self.hidden)
        if not 0 < self.bn_momentum <= 1:
            raise ConfigError(f"network.bn_momentum must be in (0, 1], got {self.bn_momentum}")


def _check_common(where: str, obj) -> None:
    if obj.obs not in INPUT_TYPES:
        raise ConfigError(f"{where}.obs must be one of {', '.join(INPUT_TYPES)}, got {obj.obs!r}")
    for name in ("size", "steps", "batch_size"):
        if getattr(obj, name) <= 0:
            raise ConfigError(f"{where}.{name} must be > 0, got {getattr(obj, name)}")


@dataclass(frozen=True)
class PretrainConfig:
    """`mlddpg pretrain`: the model loss L_m of PAPER.md section 3 fitted with Adam."""

    data: str = "data/erd/arm2-s0.npz"
    obs: str = "unrelated"
    size: int = 30000
    seeds: str = "0-4"
    out: str = "data/models/{env}-{obs}-{size}.pt"
    steps: int = 5000            # [ours] M, pre-training steps
    batch_size: int = 64         # [ours]
    lr: float = 1e-3             # [paper] alpha_m
    reward_weight: float = 10.0  # [paper] lambda_m
    target_gradient: bool = False  # [ours] gradient through the target s_{t+1}
    log_interval: int = 100
    threads: int = 1

    def __post_init__(self) -> None:
        _check_common("pretrain", self)
        _positive("pretrain", lr=self.lr, log_interval=self.log_interval, threads=self.threads)


@dataclass(frozen=True)
class TrainConfig:
    """`mlddpg train`: DDPG / ML-DDPG on a fixed ERD (PAPER.md sections 2-4)."""

    algo: Literal["ddpg", "mlddpg", "mlddpg-random"] = "mlddpg"
    data: str = "data/erd/arm2-s0.npz"
    obs: str = "unrelated"
    size: int = 30000
    seeds: str = "0-4"
    model: str = "data/models/{env}-{obs}-{size}.pt"
    out: str = "data/runs/{env}-{obs}-{size}-{algo}"
    steps: int = 40000           # [paper] learning steps (30,000 on the octopus)
    batch_size: int = 64         # [ours] as in DDPG
    actor_lr: float = 1e-4       # [paper] alpha_a
    critic_lr: float = 1e-3      # [paper] alpha_c
    gamma: float = 0.99          # [paper]
    tau: float = 1e-3            # [paper] soft target updates
    critic_l2: float = 0.002     # [paper] lambda_c, penalty (lambda_c / 2) sum ||W||^2
    saturation_weight: float = 50.0  # [paper] lambda_a
    saturation_bound: float = 5.0    # [paper] in standard deviations of the exploration data
    eval_interval: int = 100     # [paper] T
    checkpoint_interval: int = 5000
    threads: int = 1
    engine: Literal["autograd", "fused", "compiled"] = "fused"  # the same update, see fused.py
    eval_workers: int = 0        # 1: a second process on the other core shares the curve's
                                 # evaluations with the trainer (same numbers, evaluate.py)

    def __post_init__(self) -> None:
        _check_common("train", self)
        _positive("train", actor_lr=self.actor_lr, critic_lr=self.critic_lr,
                  eval_interval=self.eval_interval, saturation_bound=self.saturation_bound,
                  checkpoint_interval=self.checkpoint_interval, threads=self.threads)
        if not 0 <= self.tau <= 1 or not 0 <= self.gamma < 1:
            raise ConfigError("train.tau must be in [0, 1] and train.gamma in [0, 1)")
        if self.eval_workers not in (0, 1):
            raise ConfigError(f"train.eval_workers must be 0 or 1, got {self.eval_workers}")
        if self.critic_l2 < 0 or self.saturation_weight < 0:
            raise ConfigError("train.critic_l2 and train.saturation_weight must be >= 0")


@dataclass(frozen=True)
class EvalConfig:
    """`mlddpg eval`: the final policy on the evaluation reference, recorded for Rerun."""

    record: bool = True          # write the .rrd (recordings are not byte-deterministic)
    threads: int = 1

    def __post_init__(self) -> None:
        _positive("eval", threads=self.threads)


@dataclass(frozen=True)
class ReportConfig:
    """`mlddpg report`: Table II and friends over every run in ``runs``."""

    runs: str = "data/runs"
    evals: str = "data/eval"     # `mlddpg eval` outputs, one folder per run (optional)
    out: str = "data/report"
    final_steps: int = 1000      # [paper] c, the window of the final performance
    settle_eps: float = 0.05     # [paper] settling band
    bootstrap_samples: int = 10000
    seed: int = 0                # of the bootstrap streams
    probe: bool = True
    probe_samples: int = 4000    # ERD transitions for the representation probe (half fit, half test)

    def __post_init__(self) -> None:
        _positive("report", final_steps=self.final_steps, settle_eps=self.settle_eps,
                  bootstrap_samples=self.bootstrap_samples, probe_samples=self.probe_samples)


@dataclass(frozen=True)
class GridConfig:
    """The 2-link arm's grid that dvc.yaml's ``matrix:`` stages run over (seeds batched inside)."""

    obs: tuple[str, ...] = OBS_TYPES
    size: tuple[int, ...] = (15000, 30000, 90000)
    algo: tuple[str, ...] = ("ddpg", "mlddpg")
    seeds: str = "0-4"

    def __post_init__(self) -> None:
        _check_grid("grid", self)


def _check_grid(where: str, grid) -> None:
    for name, allowed in (("obs", INPUT_TYPES), ("algo", ALGOS)):
        bad = [v for v in getattr(grid, name) if v not in allowed]
        if bad:
            raise ConfigError(f"{where}.{name} has {bad[0]!r}; choose from {', '.join(allowed)}")
    if any(v <= 0 for v in grid.size):
        raise ConfigError(f"{where}.size must be > 0, got {list(grid.size)}")


@dataclass(frozen=True)
class OctopusGridConfig:
    """The octopus arm's own grid (PAPER.md section 7: one ERD size, 30,000 learning steps)."""

    obs: tuple[str, ...] = OBS_TYPES
    size: tuple[int, ...] = (90000,)
    algo: tuple[str, ...] = ("ddpg", "mlddpg")
    seeds: str = "0-2"
    steps: int = 30000
    collect_size: int = 90000

    def __post_init__(self) -> None:
        _check_grid("octopus_grid", self)
        _positive("octopus_grid", steps=self.steps, collect_size=self.collect_size)


@dataclass(frozen=True)
class ControlsConfig:
    """The reproduction's controls on the arm (dvc.yaml ``control-*``); no sizes, no stages."""

    size: tuple[int, ...] = ()
    tau: float = 0.01

    def __post_init__(self) -> None:
        if any(v <= 0 for v in self.size) or not 0 < self.tau <= 1:
            raise ConfigError("controls.size must be > 0 and controls.tau in (0, 1]")


@dataclass(frozen=True)
class Params:
    """The whole params.yaml."""

    arm2: Arm2Config = field(default_factory=Arm2Config)
    octopus: OctopusConfig = field(default_factory=OctopusConfig)
    collect: CollectConfig = field(default_factory=CollectConfig)
    network: NetworkConfig = field(default_factory=NetworkConfig)
    pretrain: PretrainConfig = field(default_factory=PretrainConfig)
    train: TrainConfig = field(default_factory=TrainConfig)
    eval: EvalConfig = field(default_factory=EvalConfig)
    report: ReportConfig = field(default_factory=ReportConfig)
    grid: GridConfig = field(default_factory=GridConfig)
    octopus_grid: OctopusGridConfig = field(default_factory=OctopusGridConfig)
    controls: ControlsConfig = field(default_factory=ControlsConfig)

    def env(self, name: str) -> Arm2Config | OctopusConfig:
        if name not in ENVS:
            raise ConfigError(f"unknown env {name!r}; choose one of {', '.join(ENVS)}")
        return getattr(self, name)


def _coerce(tp: Any, value: Any, where: str) -> Any:
    origin = get_origin(tp)
    if dataclasses.is_dataclass(tp):
        if not isinstance(value, dict):
            raise ConfigError(f"{where} must be a mapping, got {type(value).__name__}")
        return build(tp, value, where)
    if origin is Literal:
        if value not in get_args(tp):
            choices = ", ".join(map(str, get_args(tp)))
            raise ConfigError(f"{where} must be one of {choices}, got {value!r}")
        return value
    if origin is tuple:
        args = get_args(tp)
        if not isinstance(value, (list, tuple)):
            raise ConfigError(f"{where} must be a list, got {type(value).__name__}")
        if len(args) == 2 and args[1] is Ellipsis:
            args = (args[0],) * len(value)
        if len(args) != len(value):
            raise ConfigError(f"{where} must have {len(args)} entries, got {len(value)}")
        return tuple(_coerce(a, v, f"{where}[{i}]") for i, (a, v) in enumerate(zip(args, value)))
    if origin in (typing.Union, types.UnionType):
        if value is None and type(None) in get_args(tp):
            return None
        inner = [a for a in get_args(tp) if a is not type(None)]
        return _coerce(inner[0], value, where)
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{where} must be true or false, got {value!r}")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{where} must be an integer, got {value!r}")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{where} must be a number, got {value!r}")
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(f"{where} must be a string, got {value!r}")
        return value
    raise TypeError(f"unsupported config type {tp!r} at {where}")


def build(cls: type, raw: dict, where: str = "params") -> Any:
    """Build dataclass ``cls`` from a mapping, rejecting unknown keys and wrong types."""
    hints = typing.get_type_hints(cls)
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(raw) - names)
    if unknown:
        raise ConfigError(f"unknown key {where}.{unknown[0]} (known: {', '.join(sorted(names))})")
    kwargs = {k: _coerce(hints[k], v, f"{where}.{k}") for k, v in raw.items()}
    try:
        return cls(**kwargs)
    except TypeError as exc:  # a missing required field
        raise ConfigError(f"{where}: {exc}") from None


def load_params(path: str | Path | None = None) -> Params:
    """Read and validate a params file (default ``params.yaml`` in the working directory).

    A missing default file gives the built-in defaults; a missing explicit file is an error.
    """
    p = Path(path) if path is not None else DEFAULT_PARAMS
    if not p.exists():
        if path is None:
            return Params()
        raise ConfigError(f"params file {p} does not exist")
    try:
        raw = yaml.safe_load(p.read_text()) or {}
    except yaml.YAMLError as exc:
        raise ConfigError(f"params file {p} is not valid YAML: {str(exc).splitlines()[0]}") from None
    if not isinstance(raw, dict):
        raise ConfigError(f"params file {p} must hold a mapping at the top level")
    return build(Params, raw)


def to_dict(obj: Any) -> Any:
    """A dataclass (tree) as plain YAML/JSON-able values."""
    if dataclasses.is_dataclass(obj):
        return {f.name: to_dict(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, tuple):
        return [to_dict(v) for v in obj]
    return obj
