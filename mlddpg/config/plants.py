"""The plant registry: a name maps to its module, its params.yaml section and its Gymnasium id.

A plant module provides ``make_task(cfg, reference) -> Task``, ``make_builders(cfg) -> {obs
type: builder}`` and optionally ``make_batch(tasks, builder)`` (a vectorised evaluation batch;
the generic ``envs.batch.SeedBatch`` otherwise) and the Gymnasium class named in ``gym_entry``.
Modules are imported on first use, so looking a plant up loads no simulator (and the params
can validate a plant name). Adding a plant is one module plus one ``register`` call below
(and its constants' section in ``config.params.Params``); ``mlddpg.envs.make`` builds tasks
from here.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from types import ModuleType

from mlddpg.common.errors import ConfigError


@dataclass(frozen=True)
class Plant:
    name: str
    module: str       # e.g. "mlddpg.envs.arm2"
    section: str      # the params.yaml section with its constants
    gym_id: str
    gym_entry: str    # class name in ``module``
    eval_keys: tuple[str, ...] = ()  # constants of the evaluation, not of the plant

    def load(self) -> ModuleType:
        return importlib.import_module(self.module)


PLANTS: dict[str, Plant] = {}
GYM_EVAL_KEYS = ("eval_episodes", "eval_seed", "validation_seed")


def register(plant: Plant) -> None:
    PLANTS[plant.name] = plant


def plant(name: str) -> Plant:
    """A registered plant, or any other name as a Gymnasium env id (``envs/from_gym.py``,
    params section ``gym``; the id is checked when the env is built)."""
    if name in PLANTS:
        return PLANTS[name]
    if not name or name.startswith("-") or any(c.isspace() for c in name):
        raise ConfigError(f"unknown env {name!r}; choose one of {', '.join(PLANTS)} or a "
                          "Gymnasium env id")
    return Plant(name, "mlddpg.envs.from_gym", "gym", name, "", eval_keys=GYM_EVAL_KEYS)


def file_safe(name: str) -> str:
    """An env name as it appears in file names: '/' (Gymnasium namespaces) becomes '--'."""
    return name.replace("/", "--")


register(Plant("arm2", "mlddpg.envs.arm2", "arm2", "mlddpg/TwoLinkArm-v0", "TwoLinkArm",
               eval_keys=("eval_reference_seed", "validation_reference_seed")))
register(Plant("octopus", "mlddpg.envs.octopus", "octopus", "mlddpg/OctopusArm-v0", "OctopusArm",
               eval_keys=("eval_actions", "random_actions")))
