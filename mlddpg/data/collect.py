"""Collecting an ERD: the Ornstein-Uhlenbeck random policy on a registered plant (Sec. IV).

One collection serves every experiment of a seed: each transition stores every observation
type (o and o'), the action, the reward, the internal states s and s', and the episode
boundaries. The first n transitions do not depend on the collection's size, so smaller ERDs
are prefixes of a larger one.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from mlddpg.common.errors import UserError
from mlddpg.common.schema import to_dict
from mlddpg.common.seeding import collection_streams
from mlddpg.config.observation_types import OBS_TYPES
from mlddpg.config.params import Params
from mlddpg.data.erd import ERD, array_fields, finish, new_meta
from mlddpg.envs.make import make_builders, make_task, plant_config


def collect(params: Params, env: str, size: int, seed: int,
            progress: Callable[[int], None] | None = None) -> ERD:
    """Run the OU random policy for whole episodes until ``size`` transitions are stored.

    Random streams (reference draws, observation noise, OU) are
    ``common.seeding.collection_streams``; the episodes are generated in order, so the first n
    transitions of a collection do not depend on ``size``.
    """
    if size <= 0:
        raise UserError(f"size must be > 0, got {size}")
    cfg = plant_config(params, env)
    task = make_task(env, params, "train")
    builders = {k: b for k, b in make_builders(env, params).items() if k in OBS_TYPES}
    task_rng, noise_rngs, ou_rng = collection_streams(seed, OBS_TYPES)
    ou = task.exploration(ou_rng)
    meta = new_meta(env, to_dict(cfg), seed, {k: b.dim for k, b in builders.items()},
                    task.state_dim, task.action_dim, task.episode_steps, size=size)
    a = {k: np.zeros((size, *shape), dtype) for k, (dtype, shape) in array_fields(meta).items()}
    lo, hi = task.action_low, task.action_high
    i, episode = 0, 0
    while i < size:
        task.reset(task_rng)
        ou.reset()
        parts = task.parts()
        obs = {k: b.reset(parts, noise_rngs[k]) for k, b in builders.items()}
        state = task.state()
        done = False
        start = i
        while not done and i < size:
            u = np.clip(ou.sample(), lo, hi)
            reward, terminated, truncated = task.step(u)
            parts = task.parts()
            nxt = {k: b.step(parts, u) for k, b in builders.items()}
            next_state = task.state()
            for k in OBS_TYPES:
                a[f"obs_{k}"][i], a[f"next_obs_{k}"][i] = obs[k], nxt[k]
            a["action"][i], a["reward"][i] = u, reward
            a["state"][i], a["next_state"][i] = state, next_state
            a["episode"][i], a["step"][i] = episode, i - start
            a["terminated"][i], a["truncated"][i] = terminated, truncated
            obs, state, done = nxt, next_state, terminated or truncated
            i += 1
            if progress is not None and i % 100 == 0:
                progress(100)
        a["truncated"][i - 1] |= not a["terminated"][i - 1]  # a cut final episode
        episode += 1
    if progress is not None and size % 100:
        progress(size % 100)
    return finish(a, meta, episode)
