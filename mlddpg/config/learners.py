"""The learner registry (how actor and critic learn, orthogonal to where layer 1 comes from:
``config.algorithms``) and the settings of the learners beyond DDPG.

DDPG is the paper's; TD3 (Fujimoto, van Hoof & Meger 2018) and TD3+BC (Fujimoto & Gu 2021)
are the learners an offline-RL user reaches for today (mlddpg/learn/td3.py).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

from mlddpg.common.errors import ConfigError
from mlddpg.common.schema import positive


@dataclass(frozen=True)
class LearnerEntry:
    """A learner (how actor and critic learn, orthogonal to where layer 1 comes from), declared
    once: its name (params ``train.learner``, ``--learner``, run folder names), its label, the
    params sections it reads, and where its ``learn.learners.LearnerKind`` lives (imported on
    first use). Adding one: its kind in mlddpg/learn/learners.py and one entry here."""

    name: str
    label: str
    sections: tuple[str, ...]  # params sections recorded with its runs
    where: str

    def load(self):
        module, _, attr = self.where.partition(":")
        return getattr(importlib.import_module(module), attr)


_KINDS = "mlddpg.learn.learners"
LEARNERS: dict[str, LearnerEntry] = {e.name: e for e in (
    LearnerEntry("ddpg", "DDPG", (), f"{_KINDS}:DDPG"),          # the paper's, first
    LearnerEntry("td3", "TD3", ("td3",), f"{_KINDS}:TD3"),
    LearnerEntry("td3bc", "TD3+BC", ("td3", "td3bc"), f"{_KINDS}:TD3BC"),
)}


def learner(name: str) -> LearnerEntry:
    if name not in LEARNERS:
        raise ConfigError(f"unknown learner {name!r}; choose one of {', '.join(LEARNERS)}")
    return LEARNERS[name]


def learner_suffix(name: str | None) -> str:
    """How path templates spell a learner: nothing for ddpg, "-NAME" otherwise."""
    return "" if name in (None, "ddpg") else f"-{name}"



@dataclass(frozen=True)
class TD3Config:
    """TD3's own settings (Fujimoto et al. 2018; mlddpg/learn/td3.py), in scaled action units."""

    target_noise: float = 0.2    # [found] sigma of the target policy smoothing
    noise_clip: float = 0.5      # [found] c
    policy_delay: int = 2        # [found] critic updates per actor update

    def __post_init__(self) -> None:
        positive("td3", policy_delay=self.policy_delay)
        if self.target_noise < 0 or self.noise_clip < 0:
            raise ConfigError("td3.target_noise and td3.noise_clip must be >= 0")


@dataclass(frozen=True)
class TD3BCConfig:
    """TD3+BC's weight (Fujimoto & Gu 2021): lambda = alpha / mean |Q|."""

    alpha: float = 2.5           # [found]

    def __post_init__(self) -> None:
        positive("td3bc", alpha=self.alpha)
