"""Plants and observation models; importing this registers the Gymnasium envs.

``make_task`` and ``make_builders`` give the same interface for every plant, so the ERD
collector and the evaluator never branch on the benchmark.
"""

from __future__ import annotations

import gymnasium as gym

from mlddpg.config import Params
from mlddpg.errors import ConfigError

ENV_IDS = {"arm2": "mlddpg/TwoLinkArm-v0", "octopus": "mlddpg/OctopusArm-v0"}
_ENTRY = {"arm2": "mlddpg.envs.arm2:TwoLinkArm", "octopus": "mlddpg.envs.octopus:OctopusArm"}

for _name, _id in ENV_IDS.items():
    if _id not in gym.registry:
        gym.register(id=_id, entry_point=_ENTRY[_name])


def make_task(name: str, params: Params, reference: str = "train"):
    """The plant + target + reward of benchmark ``name`` (no observation model)."""
    cfg = params.env(name)
    if name == "arm2":
        from mlddpg.envs.arm2 import TwoLinkArmTask

        return TwoLinkArmTask(cfg, reference)
    if name == "octopus":
        from mlddpg.envs.octopus import OctopusTask

        return OctopusTask(cfg, reference)
    raise ConfigError(f"unknown env {name!r}")


def make_builders(name: str, params: Params) -> dict:
    """Both observation builders of benchmark ``name``, keyed by observation type."""
    cfg = params.env(name)
    if name == "arm2":
        from mlddpg.envs.arm2 import make_builders as arm2_builders

        return arm2_builders(cfg)
    if name == "octopus":
        from mlddpg.envs.octopus import make_builders as octopus_builders

        return octopus_builders(cfg)
    raise ConfigError(f"unknown env {name!r}")


def make_batch(name: str, params: Params, obs_type: str, k: int, reference: str = "eval"):
    """K episodes of benchmark ``name`` seen through ``obs_type``, stepped together (the
    evaluator's rollouts); the arm's is vectorised, any other plant's steps seed by seed."""
    tasks = [make_task(name, params, reference) for _ in range(k)]
    if name == "arm2":
        from mlddpg.envs.arm2 import TwoLinkArmBatch

        return TwoLinkArmBatch(tasks, make_builders(name, params)[obs_type])
    from mlddpg.envs.batch import SeedBatch

    return SeedBatch(tasks, [make_builders(name, params)[obs_type] for _ in range(k)])
