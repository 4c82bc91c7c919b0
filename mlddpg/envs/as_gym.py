"""The Gymnasium face of a task: one class for every plant.

A task (plant + target + reward, e.g. ``TwoLinkArmTask``) and an observation builder make a
``gym.Env``; the plants' registered envs subclass it only to say how they are built and what
extra ``info`` they report.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from mlddpg.common.schema import build
from mlddpg.config.observation_types import check
from mlddpg.config.plant_constants import upgrade_recorded


def check_obs_type(obs_type: str) -> str:
    check(obs_type, "obs_type")
    return obs_type


def constants(cls: type, params):
    """A plant's constants from an env's ``params`` argument: None (the defaults), an instance
    of ``cls``, or a mapping as records hold it (what an exported Minari dataset's env spec
    passes, so ``recover_environment()`` builds the plant the data came from)."""
    if params is None:
        return cls()
    if isinstance(params, cls):
        return params
    return build(cls, upgrade_recorded(cls, dict(params)), "params")


RENDER_SIZE = 480   # pixels, both sides


class TaskEnv(gym.Env):
    """Observations from ``builder``, actions clipped to the task's bounds; ``info["state"]``
    is the internal state and ``info["distance"]`` the task's distance to its target.
    ``render_mode="rgb_array"``: ``render()`` is an (H, W, 3) uint8 frame of the plant from a
    camera looking along the y axis at the x-z plane the arms move in (MuJoCo's offscreen
    renderer; headless through EGL where no display is set, ``mlddpg.envs``' MUJOCO_GL)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, task, builder, render_mode: str | None = None):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode {render_mode!r}: this env renders "
                             f"{', '.join(self.metadata['render_modes'])} (or None)")
        self.render_mode, self._renderer, self._camera = render_mode, None, None
        self.task, self.builder = task, builder
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (builder.dim,), np.float32)
        self.action_space = gym.spaces.Box(task.action_low, task.action_high, (task.action_dim,),
                                           np.float32)

    def _info(self) -> dict:
        return {"state": self.task.state(), "distance": self.task.distance()}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self.task.reset(self.np_random)
        obs = self.builder.reset(self.task.parts(), self.np_random)
        return obs.astype(np.float32), self._info()

    def step(self, action):
        u = np.clip(np.asarray(action, dtype=np.float64), self.task.action_low, self.task.action_high)
        reward, terminated, truncated = self.task.step(u)
        obs = self.builder.step(self.task.parts(), u)
        return obs.astype(np.float32), reward, terminated, truncated, self._info()

    def render(self):
        """The plant now, as an RGB frame (``render_mode="rgb_array"``); None without a mode."""
        if self.render_mode is None:
            return None
        import mujoco

        plant = self.task.plant
        if self._renderer is None:
            self._renderer = mujoco.Renderer(plant.model, RENDER_SIZE, RENDER_SIZE)
            self._camera = mujoco.MjvCamera()
            mujoco.mjv_defaultFreeCamera(plant.model, self._camera)
            self._camera.azimuth, self._camera.elevation = 90.0, 0.0   # along y, at the x-z plane
        self._renderer.update_scene(plant.data, camera=self._camera)
        return self._renderer.render()

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        super().close()
