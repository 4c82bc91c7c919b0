"""The pipeline's studies in params.yaml: which settings dvc.yaml's stage groups run over
(``grid``, ``octopus_grid``, ``controls``, ``tasks``, ``representation``, ``online_grid``,
``fqe_study``, ``study``).
They hold selections only; each run's hyperparameters are the stage configs of
``config.params``."""

from __future__ import annotations

from dataclasses import dataclass

from mlddpg.common.errors import ConfigError
from mlddpg.common.schema import positive
from mlddpg.config.algorithms import ALGORITHMS, LAYER1_MODES, OBJECTIVE_NAMES, PAIRED, objective_suffix
from mlddpg.config.learners import LEARNERS
from mlddpg.config.observation_types import OBS_TYPES, check_all


@dataclass(frozen=True)
class GridConfig:
    """The 2-link arm's grid that dvc.yaml's ``matrix:`` stages run over (seeds batched inside)."""

    obs: tuple[str, ...] = OBS_TYPES
    size: tuple[int, ...] = (15000, 30000, 90000)
    algo: tuple[str, ...] = PAIRED
    seeds: str = "0-4"

    def __post_init__(self) -> None:
        _check_grid("grid", self)


def _check_grid(where: str, grid) -> None:
    check_all(grid.obs, f"{where}.obs")
    bad = [v for v in grid.algo if v not in ALGORITHMS]
    if bad:
        raise ConfigError(f"{where}.algo has {bad[0]!r}; choose from {', '.join(ALGORITHMS)}")
    if any(v <= 0 for v in grid.size):
        raise ConfigError(f"{where}.size must be > 0, got {list(grid.size)}")


@dataclass(frozen=True)
class OctopusGridConfig:
    """The octopus arm's own grid (the paper's Sec. IV: one ERD size, 30,000 learning steps)."""

    obs: tuple[str, ...] = OBS_TYPES
    size: tuple[int, ...] = (90000,)
    algo: tuple[str, ...] = PAIRED
    seeds: str = "0-2"
    steps: int = 30000
    collect_size: int = 90000

    def __post_init__(self) -> None:
        _check_grid("octopus_grid", self)
        positive("octopus_grid", steps=self.steps, collect_size=self.collect_size)


@dataclass(frozen=True)
class ControlsConfig:
    """The reproduction's controls on the arm (dvc.yaml ``control-*``); no sizes, no stages."""

    size: tuple[int, ...] = ()
    tau: float = 0.01

    def __post_init__(self) -> None:
        if any(v <= 0 for v in self.size) or not 0 < self.tau <= 1:
            raise ConfigError("controls.size must be > 0 and controls.tau in (0, 1]")


@dataclass(frozen=True)
class RepresentationConfig:
    """The representation study (dvc.yaml ``repr-*``): the other layer-1 objectives, on one
    ERD prefix of the arm, beside the grid's DDPG and ML-DDPG and the random frozen layer."""

    objectives: tuple[str, ...] = OBJECTIVE_NAMES[1:]
    obs: tuple[str, ...] = OBS_TYPES
    size: int = 30000
    auxiliary: tuple[str, ...] = ("predictive", "self-predictive")  # DDPG, --layer1-mode auxiliary

    def __post_init__(self) -> None:
        for where, names in (("objectives", self.objectives), ("auxiliary", self.auxiliary)):
            bad = [o for o in names if o not in OBJECTIVE_NAMES]
            if bad:
                raise ConfigError(f"representation.{where} has {bad[0]!r}; choose from "
                                  f"{', '.join(OBJECTIVE_NAMES)}")
        check_all(self.obs, "representation.obs")
        positive("representation", size=self.size)


def file_safe_name(where: str, name: str) -> None:
    """A name that becomes part of output paths: one word, no separators, not hidden."""
    if not name or any(c in name for c in "/\\ ") or name.startswith("."):
        raise ConfigError(f"{where}: name {name!r} must be a file-safe word")


@dataclass(frozen=True)
class TaskConfig:
    """One extra task of dvc.yaml's ``bench-*`` stages (params ``tasks``): a Gymnasium id or minari:ID."""

    name: str                    # file-safe: its outputs are data/erd/<name>-s<seed>.npz, ...
    env: str
    size: int = 30000
    seeds: str = "0-4"
    steps: int = 20000

    def __post_init__(self) -> None:
        file_safe_name("tasks", self.name)
        positive(f"tasks.{self.name}", size=self.size, steps=self.steps)


@dataclass(frozen=True)
class OnlineRunConfig:
    """One plant of dvc.yaml's ``online-*`` stages: `mlddpg train --online` there, then offline
    learning on each seed's collected data (`--replay`)."""

    name: str                    # file-safe: its outputs are data/online/runs/<name>-<obs>-<algo>
    env: str                     # a registered plant or a Gymnasium id
    seeds: str = "0-4"
    steps: int = 40000           # learning steps (= environment steps per seed after the warm-up)

    def __post_init__(self) -> None:
        file_safe_name("online_grid.runs", self.name)
        positive(f"online_grid.runs.{self.name}", steps=self.steps)


@dataclass(frozen=True)
class OnlineGridConfig:
    """Learning while collecting in the pipeline (dvc.yaml ``online-*``): every run x obs x algo."""

    obs: tuple[str, ...] = OBS_TYPES
    algo: tuple[str, ...] = PAIRED
    runs: tuple[OnlineRunConfig, ...] = (OnlineRunConfig("arm2", "arm2"),)

    def __post_init__(self) -> None:
        check_all(self.obs, "online_grid.obs", OBS_TYPES)
        if any(a not in PAIRED for a in self.algo):
            raise ConfigError("online_grid.algo must be among ddpg, mlddpg")
        if not self.runs:
            raise ConfigError("online_grid.runs must name at least one plant (the report reads "
                              "their folders)")
        names = [r.name for r in self.runs]
        if len(set(names)) != len(names):
            raise ConfigError(f"online_grid.runs: the names {names} must differ (output folders)")


@dataclass(frozen=True)
class FQEStudyConfig:
    """The FQE study (dvc.yaml ``fqe-*``): DDPG and ML-DDPG runs on one ERD prefix of the arm
    that keep a policy every ``snapshot_interval`` steps, then `mlddpg fqe` on each (docs/fqe.md)."""

    obs: tuple[str, ...] = OBS_TYPES
    size: int = 30000            # in grid.size: ML-DDPG's layer 1 comes from the grid's model
    steps: int = 40000
    snapshot_interval: int = 4000

    def __post_init__(self) -> None:
        check_all(self.obs, "fqe_study.obs")
        positive("fqe_study", size=self.size, steps=self.steps, snapshot_interval=self.snapshot_interval)




@dataclass(frozen=True)
class StudyCell:
    """Where layer 1 comes from in one cell of the learners study: the algorithm (``ddpg``:
    learned end to end, ``mlddpg``: a pre-trained layer, frozen), the objective it was
    pre-trained (or, in mode auxiliary, keeps learning) with, and ``model``, the suffix of
    the pre-trained file that dvc.yaml names as the cell's dependency (the grid's predictive
    layer has none, repr-pretrain's are "-OBJECTIVE"; spelled out because dvc.yaml cannot
    compute it, checked here)."""

    name: str                    # file-safe: the cell's run folders data/study/runs/...-<name>-<learner>
    algo: str = "mlddpg"
    objective: str = OBJECTIVE_NAMES[0]
    mode: str = "frozen"
    model: str = ""

    def __post_init__(self) -> None:
        file_safe_name("study.cells", self.name)
        if self.algo not in PAIRED:
            raise ConfigError(f"study cell {self.name}: algo must be ddpg or mlddpg, got {self.algo!r}")
        if self.objective not in OBJECTIVE_NAMES:
            raise ConfigError(f"study cell {self.name}: unknown objective {self.objective!r}; choose "
                              f"from {', '.join(OBJECTIVE_NAMES)}")
        if self.mode not in LAYER1_MODES or (self.mode == "auxiliary" and self.algo != "ddpg"):
            raise ConfigError(f"study cell {self.name}: mode must be frozen, or auxiliary with algo "
                              f"ddpg (a layer that keeps learning), got {self.algo} {self.mode!r}")
        want = objective_suffix(self.objective) if self.uses_model else ""
        if self.model != want:
            raise ConfigError(f"study cell {self.name}: model must be {want!r} (the file "
                              f"`mlddpg train` reads for it), got {self.model!r}")

    @property
    def uses_model(self) -> bool:
        return self.algo == "mlddpg" and self.mode == "frozen"


_CELLS = (StudyCell("end-to-end", "ddpg"), StudyCell("predictive"),
          StudyCell("reward", objective="reward", model="-reward"),
          StudyCell("predictive-aux", "ddpg", mode="auxiliary"))


@dataclass(frozen=True)
class StudyConfig:
    """The learners study (dvc.yaml ``study-*``, docs/results/modern.md): every learner x cell
    x observation type on one ERD prefix of the arm (``cells``), and on each benchmark
    (``bench_cells``, whose layers are bench-pretrain's predictive ones), each cell paired
    with the paper's ML-DDPG (learner ddpg, cell predictive) and with the same learner's
    end-to-end cell, seed by seed."""

    learners: tuple[str, ...] = ("ddpg", "td3bc")
    obs: tuple[str, ...] = OBS_TYPES
    size: int = 30000            # in grid.size, and representation.size for other objectives
    cells: tuple[StudyCell, ...] = _CELLS
    bench_obs: tuple[str, ...] = ("unrelated",)
    bench_cells: tuple[StudyCell, ...] = (_CELLS[0], _CELLS[1], _CELLS[3])

    def __post_init__(self) -> None:
        bad = [v for v in self.learners if v not in LEARNERS]
        if bad:
            raise ConfigError(f"study.learners has {bad[0]!r}; choose from {', '.join(LEARNERS)}")
        check_all(self.obs, "study.obs")
        check_all(self.bench_obs, "study.bench_obs")
        positive("study", size=self.size)
        for where, cells in (("cells", self.cells), ("bench_cells", self.bench_cells)):
            names = [c.name for c in cells]
            if len(set(names)) != len(names):
                raise ConfigError(f"study.{where}: the names {names} must differ (output folders)")
        other = [c.name for c in self.bench_cells if c.model]
        if other:
            raise ConfigError(f"study.bench_cells: {other[0]} needs a layer pre-trained with "
                              "another objective, which the extra tasks' stages do not make")
