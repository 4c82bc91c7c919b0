"""params.yaml -> validated, frozen dataclasses, one per stage.

Every [ours] value of docs/plants.md and every setting of the paper's Sec. IV lives in
params.yaml. The stage configs hold hyperparameters only; the default selections and paths
of a stage (``train.algo``, ``train.data``, ...) are parsed into ``TrainDefaults`` and
``PretrainDefaults``, from which ``mlddpg.build`` builds a run's one identity
(``runs.spec.RunSpec``).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Literal

import yaml

from mlddpg.common.errors import ConfigError
from mlddpg.common.schema import OMIT_DEFAULT, build, positive, to_dict  # noqa: F401 (re-exported)
from mlddpg.config.algorithms import ALGORITHMS, LAYER1_MODES, OBJECTIVE_NAMES
from mlddpg.config.grids import (  # noqa: F401
    ControlsConfig,
    FQEStudyConfig,
    GridConfig,
    OctopusGridConfig,
    OnlineGridConfig,
    OnlineRunConfig,
    RepresentationConfig,
    StudyCell,
    StudyConfig,
    TaskConfig,
)
from mlddpg.config.learners import LEARNERS, TD3BCConfig, TD3Config
from mlddpg.config.observation_types import check
from mlddpg.config.plant_constants import Arm2Config, GymConfig, OctopusConfig, OUConfig  # noqa: F401 (re-exported)
from mlddpg.config.plants import plant
from mlddpg.config.tuning import TuneConfig

DEFAULT_PARAMS = Path("params.yaml")
_OMIT = {OMIT_DEFAULT: True}  # a field added later: records written before it still load
_CHOICES = {"bn_init": ("unit", "data"), "bn_placement": ("input", "every-layer", "fixed"),
            "critic_action": ("layer2", "input"), "actor_output": ("linear", "tanh")}


@dataclass(frozen=True)
class CollectConfig:
    """`mlddpg collect`: which plant, how many transitions, which seed, where."""

    env: str = "arm2"            # a registered plant (mlddpg/config/plants.py)
    size: int = 90000
    seed: int = 0
    out: str = "data/erd/{env}-s{seed}.npz"

    def __post_init__(self) -> None:
        if self.size <= 0:
            raise ConfigError(f"collect.size must be > 0, got {self.size}")
        plant(self.env)  # a registered plant or a Gymnasium id (checked when it is built)


@dataclass(frozen=True)
class NetworkConfig:
    """The paper's network description and Sec. IV: hidden width 100 everywhere; ReLU, batch norm
    [ours]; the ablations' options (learn/nets.py) are left out of records at their defaults."""

    hidden: int = 100
    batch_norm: bool = True      # on the observation input, part of layer 1
    bn_momentum: float = 0.01    # running statistics: stat <- (1 - m) stat + m batch_stat
    bn_init: Literal["unit", "data"] = "unit"  # running statistics start at (0, 1) or at the
                                 # ERD's input mean and variance (before the targets are copied)
    bn_placement: Literal["input", "every-layer", "fixed"] = field(default="input", metadata=_OMIT)
    critic_action: Literal["layer2", "input"] = field(default="layer2", metadata=_OMIT)
    actor_output: Literal["linear", "tanh"] = field(default="linear", metadata=_OMIT)
    # [ours] why batch norm costs DDPG (docs/results/fidelity.md): one change each
    bn_affine: bool = field(default=True, metadata=_OMIT)   # learned scale and shift
    bn_actor_loss: Literal["batch", "running"] = field(default="batch", metadata=_OMIT)  # the
                                 # statistics the critic's batch norm uses in the actor's loss
    bn_target: Literal["running", "batch"] = field(default="running", metadata=_OMIT)  # those the
                                 # target networks normalise with

    def __post_init__(self) -> None:
        positive("network", hidden=self.hidden)
        changed = [k for k, d in (("bn_affine", True), ("bn_actor_loss", "batch"),
                                  ("bn_target", "running")) if getattr(self, k) != d]
        if changed and (not self.batch_norm or self.bn_placement == "fixed"):
            raise ConfigError(f"network.{changed[0]} needs network.batch_norm: true and a "
                              "bn_placement other than fixed (a fixed standardisation has none)")
        for key, allowed in _CHOICES.items():
            if getattr(self, key) not in allowed:
                raise ConfigError(f"network.{key} must be {' or '.join(allowed)}, got {getattr(self, key)!r}")
        if not self.batch_norm and self.bn_placement != "input":
            raise ConfigError("network.bn_placement needs network.batch_norm: true")
        if not 0 < self.bn_momentum <= 1:
            raise ConfigError(f"network.bn_momentum must be in (0, 1], got {self.bn_momentum}")

    @property
    def data_stats(self) -> bool:
        """Whether layer 1's statistics come from the data (bn_init data, or fixed)."""
        return self.batch_norm and (self.bn_init == "data" or self.bn_placement == "fixed")


@dataclass(frozen=True)
class PretrainDefaults:
    """`mlddpg pretrain`'s default selections and paths (params.yaml ``pretrain``)."""

    data: str = "data/erd/arm2-s0.npz"
    obs: str = "unrelated"
    size: int = 30000
    seeds: str = "0-4"
    out: str = "data/models/{env}-{obs}-{size}{objective}.pt"  # {objective}: "" for predictive

    def __post_init__(self) -> None:
        check(self.obs, "pretrain.obs")
        positive("pretrain", size=self.size)


@dataclass(frozen=True)
class TrainDefaults:
    """`mlddpg train`'s default selections and paths (params.yaml ``train``)."""

    algo: str = "mlddpg"
    data: str = "data/erd/arm2-s0.npz"
    obs: str = "unrelated"
    size: int = 30000
    seeds: str = "0-4"
    model: str = "data/models/{env}-{obs}-{size}{objective}.pt"
    out: str = "data/runs/{env}-{obs}-{size}-{algo}{objective}{learner}{mode}"

    def __post_init__(self) -> None:
        check(self.obs, "train.obs")
        positive("train", size=self.size)
        if self.algo not in ALGORITHMS:
            raise ConfigError(f"train.algo must be one of {', '.join(ALGORITHMS)}, got {self.algo!r}")


@dataclass(frozen=True)
class PretrainConfig:
    """`mlddpg pretrain`: the model loss L_m (the paper's ML-DDPG section; docs/method.md)
    fitted with Adam."""

    steps: int = 5000            # [ours] M, pre-training steps
    batch_size: int = 64         # [ours]
    lr: float = 1e-3             # [paper] alpha_m
    reward_weight: float = 10.0  # [paper] lambda_m
    target_gradient: bool = False  # [ours] gradient through the target s_{t+1}
    objective: str = "predictive"  # the paper's L_m; or a contrast (mlddpg/learn/objectives.py)
    ema: float = field(default=0.01, metadata=_OMIT)  # [ours] self-predictive: the EMA target's rate
    horizon: int = field(default=5, metadata=_OMIT)   # [ours] multistep: steps of the latent rollout
    log_interval: int = 100
    threads: int = 1

    def __post_init__(self) -> None:
        positive("pretrain", steps=self.steps, batch_size=self.batch_size, lr=self.lr,
                 log_interval=self.log_interval, threads=self.threads, horizon=self.horizon)
        if not 0 < self.ema <= 1:
            raise ConfigError(f"pretrain.ema must lie in (0, 1], got {self.ema}")
        if self.objective not in OBJECTIVE_NAMES:
            raise ConfigError(f"pretrain.objective must be one of {', '.join(OBJECTIVE_NAMES)}, "
                              f"got {self.objective!r}")


@dataclass(frozen=True)
class TrainConfig:
    """`mlddpg train`: DDPG / ML-DDPG on a fixed ERD (the paper's method and Sec. IV; docs/method.md)."""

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
    threads: int = 0             # 0: the one thread rule (mlddpg/common/threads.py)
    engine: Literal["auto", "eager", "compiled"] = "auto"  # one update either way (learn/engine.py)
    eval_workers: int = 0        # 1: a second process on the other core shares the curve's
                                 # evaluations with the trainer (same numbers,
                                 # evaluate/during_training.py)
    learner: str = field(default="ddpg", metadata=_OMIT)  # ddpg | td3 | td3bc (config/learners.py)
    snapshot_interval: int = field(default=0, metadata=_OMIT)  # > 0: RUN/policies/step-<n>.pt
                                 # every n learning steps (policies for `mlddpg fqe` to rank)
    layer1_mode: str = field(default="frozen", metadata=_OMIT)  # [paper] frozen | auxiliary: layer 1
                                 # keeps learning with the objective beside the critic (learn/auxiliary.py)
    aux_weight: float = field(default=1.0, metadata=_OMIT)  # [ours] auxiliary: the objective's weight

    def __post_init__(self) -> None:
        if self.learner not in LEARNERS:
            raise ConfigError(f"train.learner must be one of {', '.join(LEARNERS)}, got {self.learner!r}")
        if self.layer1_mode not in LAYER1_MODES:
            raise ConfigError(f"train.layer1_mode must be one of {', '.join(LAYER1_MODES)}, got "
                              f"{self.layer1_mode!r}")
        if self.aux_weight < 0:
            raise ConfigError(f"train.aux_weight must be >= 0, got {self.aux_weight}")
        if self.snapshot_interval < 0:
            raise ConfigError(f"train.snapshot_interval must be >= 0 (0: off), got {self.snapshot_interval}")
        positive("train", steps=self.steps, batch_size=self.batch_size, actor_lr=self.actor_lr,
                 critic_lr=self.critic_lr, eval_interval=self.eval_interval,
                 saturation_bound=self.saturation_bound, checkpoint_interval=self.checkpoint_interval)
        if self.threads < 0:
            raise ConfigError(f"train.threads must be >= 0 (0: automatic), got {self.threads}")
        if not 0 <= self.tau <= 1 or not 0 <= self.gamma < 1:
            raise ConfigError("train.tau must be in [0, 1] and train.gamma in [0, 1)")
        if self.eval_workers not in (0, 1):
            raise ConfigError(f"train.eval_workers must be 0 or 1, got {self.eval_workers}")
        if self.critic_l2 < 0 or self.saturation_weight < 0:
            raise ConfigError("train.critic_l2 and train.saturation_weight must be >= 0")


@dataclass(frozen=True)
class OnlineConfig:
    """`mlddpg train --online`: learning while collecting (learn/online_learning.py, docs/method.md)."""

    warmup: int = 1000           # [ours] OU exploration steps per seed before learning starts
    noise_fraction: float = 0.0  # [ours] exploration std / half the action range; 0: the
                                 # plant's collection value (ou.std_fraction, 1/5)
    model_steps: int = 1         # [ours] model-loss updates per learning step (ML-DDPG)
    model_sync: int = 1000       # [ours] learning steps between copies of the model's layer 1

    def __post_init__(self) -> None:
        positive("online", warmup=self.warmup, model_sync=self.model_sync)
        if self.noise_fraction < 0 or self.model_steps < 0:
            raise ConfigError("online.noise_fraction and online.model_steps must be >= 0")


@dataclass(frozen=True)
class FQEConfig:
    """`mlddpg fqe`: fitted Q evaluation of a run's policies on fixed data (evaluate/fqe.py,
    docs/fqe.md); gamma is the run's own."""

    steps: int = 20000           # [ours] regression steps
    lr: float = 1e-3             # [ours] Adam (the paper's critic rate)
    batch: int = 64              # [ours] transitions per member per step (the learner's batch)
    target_update: int = 100     # [ours] steps between copies of Q into Q' (1000 left 20 copies
                                 # in 20,000 steps: too few backups for gamma 0.99, docs/results/fqe.md)
    hidden: int = 100            # [ours] units of Q's two hidden layers (the paper's critic width)
    truth_episodes: int = 20     # rollouts per policy and seed for the check against the truth
                                 # (0: none; a plant that cannot run gets none either)
    bootstrap_samples: int = 2000
    seed: int = 0                # of the bootstrap streams
    threads: int = 1

    def __post_init__(self) -> None:
        positive("fqe", steps=self.steps, lr=self.lr, batch=self.batch, hidden=self.hidden,
                 target_update=self.target_update, bootstrap_samples=self.bootstrap_samples,
                 threads=self.threads)
        if self.truth_episodes < 0:
            raise ConfigError(f"fqe.truth_episodes must be >= 0, got {self.truth_episodes}")


@dataclass(frozen=True)
class EvalConfig:
    """`mlddpg eval`: the final policy on the evaluation reference, recorded for Rerun."""

    record: bool = True          # write the .rrd (recordings are not byte-deterministic)
    threads: int = 1

    def __post_init__(self) -> None:
        positive("eval", threads=self.threads)


@dataclass(frozen=True)
class ReportFamily:
    """One family of paired comparisons, Holm-corrected together (docs/method.md#endpoints)."""

    name: str
    settings: tuple[str, ...]    # globs over the report's ``env/obs/size`` settings

    def __post_init__(self) -> None:
        if not self.name or not self.settings:
            raise ConfigError("report.families: each family needs a name and at least one setting")


@dataclass(frozen=True)
class ScoreReference:
    """A task's upper reference for the rliable aggregate; its lower one is the zero-action
    return on the evaluation reference."""

    env: str
    high: float


@dataclass(frozen=True)
class ReportConfig:
    """`mlddpg report`: Table II and friends over every run in ``runs``."""

    runs: str = "data/runs"
    evals: str = "data/eval"     # `mlddpg eval` outputs, one folder per run (optional)
    fqe: str = "data/fqe"        # `mlddpg fqe` outputs, one folder per run (optional)
    out: str = "data/report"
    final_steps: int = 1000      # [paper] c, the window of the final performance
    settle_eps: float = 0.05     # [paper] settling band
    bootstrap_samples: int = 10000
    seed: int = 0                # of the bootstrap streams
    probe: bool = True
    probe_samples: int = 4000    # ERD transitions for the representation probe (half fit, half test)
    # [ours] families of ML-DDPG minus DDPG comparisons; none: one family of every setting
    families: tuple[ReportFamily, ...] = field(default=(), metadata=_OMIT)
    # [ours] the reward's upper bound per env, for the aggregate's normalised scores
    references: tuple[ScoreReference, ...] = field(default=(ScoreReference("arm2", 0.0),),
                                                   metadata=_OMIT)
    aggregate_samples: int = field(default=2000, metadata=_OMIT)  # the aggregate's bootstrap

    def __post_init__(self) -> None:
        positive("report", final_steps=self.final_steps, settle_eps=self.settle_eps,
                  bootstrap_samples=self.bootstrap_samples, probe_samples=self.probe_samples,
                  aggregate_samples=self.aggregate_samples)
        names = [f.name for f in self.families]
        if len(set(names)) != len(names):
            raise ConfigError(f"report.families: two families named {names}")
        envs = [r.env for r in self.references]
        if len(set(envs)) != len(envs):
            raise ConfigError(f"report.references: an env listed twice in {envs}")


@dataclass(frozen=True)
class Params:
    """The whole params.yaml."""

    arm2: Arm2Config = field(default_factory=Arm2Config)
    octopus: OctopusConfig = field(default_factory=OctopusConfig)
    gym: GymConfig = field(default_factory=GymConfig)
    collect: CollectConfig = field(default_factory=CollectConfig)
    network: NetworkConfig = field(default_factory=NetworkConfig)
    pretrain: PretrainConfig = field(default_factory=PretrainConfig)
    train: TrainConfig = field(default_factory=TrainConfig)
    eval: EvalConfig = field(default_factory=EvalConfig)
    online: OnlineConfig = field(default_factory=OnlineConfig)
    fqe: FQEConfig = field(default_factory=FQEConfig)
    fqe_study: FQEStudyConfig = field(default_factory=FQEStudyConfig)
    study: StudyConfig = field(default_factory=StudyConfig)
    td3: TD3Config = field(default_factory=TD3Config)
    td3bc: TD3BCConfig = field(default_factory=TD3BCConfig)
    report: ReportConfig = field(default_factory=ReportConfig)
    grid: GridConfig = field(default_factory=GridConfig)
    octopus_grid: OctopusGridConfig = field(default_factory=OctopusGridConfig)
    controls: ControlsConfig = field(default_factory=ControlsConfig)
    tasks: tuple[TaskConfig, ...] = ()
    representation: RepresentationConfig = field(default_factory=RepresentationConfig)
    online_grid: OnlineGridConfig = field(default_factory=OnlineGridConfig)
    pretrain_defaults: PretrainDefaults = field(default_factory=PretrainDefaults)
    train_defaults: TrainDefaults = field(default_factory=TrainDefaults)
    tune: TuneConfig = field(default_factory=TuneConfig)


# params.yaml keeps a stage's selections beside its hyperparameters; they parse apart
_SPLIT = {"pretrain": ("pretrain_defaults", PretrainDefaults),
          "train": ("train_defaults", TrainDefaults)}


def _split_sections(raw: dict) -> dict:
    out = {k: v for k, v in raw.items() if k not in {t for t, _ in _SPLIT.values()}}
    for section, (target, cls) in _SPLIT.items():
        sec = raw.get(section)
        if isinstance(sec, dict):
            names = {f.name for f in fields(cls)}
            out[section] = {k: v for k, v in sec.items() if k not in names}
            out[target] = {k: v for k, v in sec.items() if k in names}
    return out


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
    return build(Params, _split_sections(_renamed(raw, p)))


RENAMED = {"benchmarks": "tasks"}   # an old params file's section -> its name now


def _renamed(raw: dict, path: Path) -> dict:
    """An old params file still loads: each renamed section is read under its new name, with
    one line on stderr naming it."""
    for old, new in RENAMED.items():
        if old in raw and new not in raw:
            print(f"{path}: section `{old}` is now `{new}` (read as `{new}`; rename it)", file=sys.stderr)
            raw = {(new if k == old else k): v for k, v in raw.items()}
    return raw


