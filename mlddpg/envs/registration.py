"""The plants' Gymnasium ids (``mlddpg/TwoLinkArm-v0``, ``mlddpg/OctopusArm-v0``), registered
when ``mlddpg.envs`` is imported (the package runs ``register_plants`` once), the way Gymnasium
packages do: ``import mlddpg.envs`` or ``gym.register_envs(mlddpg.envs)`` before
``gym.make("mlddpg/TwoLinkArm-v0")``, or ``gym.make("mlddpg.envs:mlddpg/TwoLinkArm-v0")`` with no
import before it. An id is registered lazily (its entry point names the plant's module, loaded
by the first ``gym.make``), so the registration loads no simulator.

Rendering is headless by default: without a display (no ``DISPLAY``) ``MUJOCO_GL`` is set to
``egl`` here, a value already set kept. mujoco reads it once, at its import, and the package
imports this module before any module that imports mujoco."""

from __future__ import annotations

import os

import gymnasium as gym

if not os.environ.get("DISPLAY"):
    os.environ.setdefault("MUJOCO_GL", "egl")

from mlddpg.config.plants import PLANTS


def register_plants() -> list[str]:
    """Register every plant's Gymnasium id not registered yet (calling it again, or
    re-importing the package, changes nothing and warns of nothing); the ids registered now."""
    new = [p for p in PLANTS.values() if p.gym_id not in gym.registry]
    for p in new:
        gym.register(id=p.gym_id, entry_point=f"{p.module}:{p.gym_entry}")
    return [p.gym_id for p in new]
