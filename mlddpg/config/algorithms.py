"""The algorithm registry: each entry says which layer 1 its actor and critic start from.

``learned``: layer 1 is trained with the rest (DDPG). ``pretrained``: layer 1 is the model
network's, copied and frozen (ML-DDPG, the paper's ML-DDPG section; docs/method.md).
``random``: a freshly
initialised layer 1, frozen (a control). ``mlddpg.learn.layer1`` maps each kind to the code that
provides it; the trainer only ever sees the resulting ``layer1``. Adding an algorithm
that is this loop with another layer 1 is one entry here (and a kind there if it is new).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Literal

from mlddpg.common.errors import ConfigError
from mlddpg.config.learners import LEARNERS

Layer1Kind = Literal["learned", "pretrained", "random"]


@dataclass(frozen=True)
class Algorithm:
    name: str
    label: str        # as the report and figures name it
    layer1: Layer1Kind


ALGORITHMS: dict[str, Algorithm] = {a.name: a for a in (
    Algorithm("ddpg", "DDPG", "learned"),
    Algorithm("mlddpg", "ML-DDPG", "pretrained"),
    Algorithm("mlddpg-random", "ML-DDPG, random layer 1", "random"),
)}
PAIRED = ("ddpg", "mlddpg")  # the report's paired comparison: second minus first
LAYER1_MODES = ("frozen", "auxiliary")  # train.layer1_mode: the paper's, and one that keeps learning


@dataclass(frozen=True)
class ObjectiveEntry:
    """A layer-1 pre-training objective, declared once: its name (params, CLI, file names, the
    report) and where its loss lives, imported on first use as a plant's module is. An
    objective is a parameter of pre-training, not an algorithm: `--algo mlddpg` trains on
    whatever layer the model file holds. Adding one: its ``Objective`` in mlddpg/learn/
    objectives.py and one entry here."""

    name: str
    where: str  # "module:attribute" of its ``learn.objectives.Objective``

    def load(self):
        module, _, attr = self.where.partition(":")
        return getattr(importlib.import_module(module), attr)


_LOSSES = "mlddpg.learn.objectives"
OBJECTIVES: dict[str, ObjectiveEntry] = {o.name: o for o in (
    ObjectiveEntry("predictive", "mlddpg.learn.pretrain:PREDICTIVE"),   # the paper's L_m, first
    ObjectiveEntry("reconstruction", f"{_LOSSES}:RECONSTRUCTION"),
    ObjectiveEntry("inverse", f"{_LOSSES}:INVERSE"),
    ObjectiveEntry("reward", f"{_LOSSES}:REWARD"),
    ObjectiveEntry("next-observation", f"{_LOSSES}:NEXT_OBSERVATION"),
    ObjectiveEntry("self-predictive", "mlddpg.learn.pretrain:SELF_PREDICTIVE"),
    ObjectiveEntry("sale", f"{_LOSSES}:SALE"),
    ObjectiveEntry("multistep", f"{_LOSSES}:MULTISTEP"),
)}
OBJECTIVE_NAMES = tuple(OBJECTIVES)


def algorithm(name: str) -> Algorithm:
    if name not in ALGORITHMS:
        raise ConfigError(f"unknown algo {name!r}; choose one of {', '.join(ALGORITHMS)}")
    return ALGORITHMS[name]


def label(name: str) -> str:
    """The report's name of an algorithm, "mlddpg:OBJECTIVE" for another layer-1 objective,
    "/aux" after it for layer-1 mode auxiliary, "ALGO+LEARNER" for another learner than DDPG
    ("ML-DDPG (self-predictive, auxiliary), TD3+BC")."""
    name, _, learner_name = name.partition("+")
    aux = name.endswith(AUX)
    algo, _, objective = name.removesuffix(AUX).partition(":")
    base = ALGORITHMS[algo].label if algo in ALGORITHMS else algo
    detail = ", ".join(x for x in (objective, "auxiliary" if aux else "") if x)
    base = f"{base} ({detail})" if detail else base
    return f"{base}, {LEARNERS[learner_name].label}" if learner_name in LEARNERS else base


AUX = "/aux"  # a run key's mark of layer-1 mode auxiliary


def run_algo(algo: str, objective: str | None, learner_name: str | None = None,
             mode: str | None = None) -> str:
    """How the report keys a run: the algorithm, "ALGO:OBJECTIVE" for another objective,
    "ALGO:OBJECTIVE/aux" (the objective always named) for layer-1 mode auxiliary, "+LEARNER"
    after it for another learner than DDPG."""
    if mode == "auxiliary":
        key = f"{algo}:{objective or OBJECTIVE_NAMES[0]}{AUX}"
    else:
        key = algo if objective in (None, OBJECTIVE_NAMES[0]) else f"{algo}:{objective}"
    return key if learner_name in (None, "ddpg") else f"{key}+{learner_name}"


def mode_suffix(mode: str | None) -> str:
    """How path templates spell a layer-1 mode: nothing for the paper's frozen layer, "-aux"
    for auxiliary."""
    return "-aux" if mode == "auxiliary" else ""


def objective_suffix(objective: str | None) -> str:
    """How path templates spell an objective: nothing for the paper's, "-NAME" otherwise."""
    return "" if objective in (None, OBJECTIVE_NAMES[0]) else f"-{objective}"
