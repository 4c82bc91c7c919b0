"""Building a plant's task, observation builders and evaluation batch by registry name.

``make_task``, ``make_builders`` and ``make_batch`` give the same interface for every plant,
so the ERD collector and the evaluator never branch on the benchmark (importing it, like any
module of ``mlddpg.envs``, registers the plants' Gymnasium ids: ``registration.py``).
"""

from __future__ import annotations

import dataclasses

import gymnasium as gym

from mlddpg.config.params import Params
from mlddpg.config.plants import plant
from mlddpg.envs.task import Task


def plant_config(params: Params, name: str):
    """The constants of plant ``name`` in ``params`` (a section shared by many envs, such as
    ``gym``, gets the env's own id)."""
    cfg = getattr(params, plant(name).section)
    return dataclasses.replace(cfg, id=name) if hasattr(cfg, "id") else cfg


def lasting(params: Params, name: str, steps: int) -> Params:
    """``params`` under which no episode of benchmark ``name`` is cut by a Gymnasium time limit
    before ``steps`` control steps (``gym.max_episode_steps`` raised where the env's own limit is
    shorter); a registered plant's tasks count their steps themselves (``Task.episode_steps``)."""
    cfg = plant_config(params, name)
    if not hasattr(cfg, "max_episode_steps"):
        return params
    own = cfg.max_episode_steps or (gym.spec(name).max_episode_steps or 1000)
    if own >= steps:
        return params
    return dataclasses.replace(params, gym=dataclasses.replace(params.gym, max_episode_steps=steps))


def eval_episodes(name: str, params: Params) -> int:
    """Episodes per seed in one evaluation (1 for a plant with one fixed evaluation reference)."""
    return int(getattr(plant_config(params, name), "eval_episodes", 1))


def validation_warmup(name: str, params: Params) -> int:
    """Random actions before a validation episode's policy acts (`mlddpg tune`): the octopus,
    which starts at rest before one fixed food, validates after a random excitation of its own
    (``octopus.random_actions`` long); a plant whose validation reference has its own targets or
    reset seeds starts as its evaluation does (0)."""
    return int(getattr(plant_config(params, name), "random_actions", 0))


def make_task(name: str, params: Params, reference: str = "train", episode: int = 0) -> Task:
    """The plant + target + reward of benchmark ``name`` (no observation model); ``episode``
    picks one of an evaluation's episodes where a plant has several."""
    return plant(name).load().make_task(plant_config(params, name), reference, episode)


def make_builders(name: str, params: Params) -> dict:
    """Every observation builder of benchmark ``name``, keyed by observation type."""
    return plant(name).load().make_builders(plant_config(params, name))


def make_batch(name: str, params: Params, obs_type: str, k: int, reference: str = "eval"):
    """K x E episodes of benchmark ``name`` seen through ``obs_type``, stepped together (the
    evaluator's rollouts; row k * E + e is seed k's episode e, E = ``eval_episodes``); a
    plant's own vectorised batch where it has one."""
    module = plant(name).load()
    e = eval_episodes(name, params) if reference in ("eval", "validation") else 1
    tasks = [make_task(name, params, reference, i % e) for i in range(k * e)]
    if hasattr(module, "make_batch"):
        return module.make_batch(tasks, make_builders(name, params)[obs_type])
    from mlddpg.envs.batch import SeedBatch

    return SeedBatch(tasks, [make_builders(name, params)[obs_type] for _ in tasks])


def with_plant(params: Params, name: str, constants: dict) -> Params:
    """``params`` with plant ``name``'s constants replaced by ``constants`` (e.g. an ERD's);
    the evaluation's own keys (``Plant.eval_keys``) stay those of ``params``."""
    from mlddpg.common.schema import build
    from mlddpg.config.plant_constants import upgrade_recorded

    p = plant(name)
    section, cfg = p.section, plant_config(params, name)
    merged = upgrade_recorded(type(cfg), constants) | {k: getattr(cfg, k) for k in p.eval_keys}
    return dataclasses.replace(params, **{section: build(type(cfg), merged, f"{section} (recorded)")})


def plant_differences(params: Params, name: str, constants: dict) -> list[str]:
    """'key: data X, params Y' for every plant constant of ``params`` that differs from the
    recorded ``constants`` (evaluation keys do not count)."""
    from mlddpg.common.schema import to_dict
    from mlddpg.config.plant_constants import upgrade_recorded

    p = plant(name)
    mine = to_dict(plant_config(params, name))
    constants = upgrade_recorded(type(plant_config(params, name)), constants)
    return [f"{p.section}.{k}: data {constants.get(k)!r}, params {v!r}"
            for k, v in mine.items() if k not in p.eval_keys and constants.get(k) != v]
