"""The 2-link arm of BENCHMARKS.md section 1 in MuJoCo, as a task and a Gymnasium env.

Coordinates: the arm moves in MuJoCo's x-z plane. We call the planar coordinates (x, y) with
y = MuJoCo's z (up). theta_1 is measured from hanging straight down, theta_2 relative to link 1,
so the tip is at (l1 sin t1 + l2 sin(t1 + t2), -l1 cos t1 - l2 cos(t1 + t2)).
"""

from __future__ import annotations

import math
from importlib import resources

import mujoco
import numpy as np

from mlddpg.config import Arm2Config
from mlddpg.envs.gymenv import TaskEnv, check_obs_type
from mlddpg.envs.observations import (
    Parts,
    RedundantObservation,
    StateObservation,
    UnrelatedObservation,
)
from mlddpg.errors import ConfigError, SimulationError

ASSET = "arm2.xml"
JOINTS = ("shoulder", "elbow")
ACTUATORS = ("shoulder_motor", "elbow_motor")
REFERENCES = ("train", "eval")


def forward_kinematics(theta: np.ndarray, link_length=(1.0, 1.0)) -> np.ndarray:
    """Planar tip position (x, y) for joint angles theta (..., 2)."""
    theta = np.asarray(theta, dtype=np.float64)
    l1, l2 = link_length
    t1, t12 = theta[..., 0], theta[..., 0] + theta[..., 1]
    return np.stack((l1 * np.sin(t1) + l2 * np.sin(t12), -l1 * np.cos(t1) - l2 * np.cos(t12)), -1)


def build_model(cfg: Arm2Config) -> mujoco.MjModel:
    """Compile assets/arm2.xml with the geometry, masses, gears and damping of ``cfg``."""
    xml = resources.files("mlddpg.envs").joinpath("assets", ASSET).read_text()
    spec = mujoco.MjSpec.from_string(xml)
    spec.option.timestep = cfg.physics_dt
    spec.option.gravity = [0.0, 0.0, -cfg.gravity]
    (l1, l2), (m1, m2) = cfg.link_length, cfg.link_mass
    spec.geom("upper_arm_geom").fromto = [0, 0, 0, 0, 0, -l1]
    spec.geom("upper_arm_geom").mass = m1
    spec.body("forearm").pos = [0, 0, -l1]
    spec.geom("forearm_geom").fromto = [0, 0, 0, 0, 0, -l2]
    spec.geom("forearm_geom").mass = m2
    spec.site("tip").pos = [0, 0, -l2]
    for joint, damping in zip(JOINTS, cfg.damping):
        spec.joint(joint).damping[0] = damping
    for actuator, gear in zip(ACTUATORS, cfg.gear):
        spec.actuator(actuator).gear[0] = gear
    return spec.compile()


class TwoLinkArmPlant:
    """MuJoCo model and data of the arm; every quantity is read through named elements."""

    def __init__(self, cfg: Arm2Config):
        self.cfg = cfg
        self.model = build_model(cfg)
        self.data = mujoco.MjData(self.model)
        m = self.model
        self._qadr = np.array([m.joint(j).qposadr[0] for j in JOINTS])
        self._vadr = np.array([m.joint(j).dofadr[0] for j in JOINTS])
        self._act = np.array([m.actuator(a).id for a in ACTUATORS])
        self._tip = m.site("tip").id
        self._mocap = m.body("reference").mocapid[0]
        self._warnings = np.array([int(mujoco.mjtWarning.mjWARN_BADQACC),
                                   int(mujoco.mjtWarning.mjWARN_BADQPOS),
                                   int(mujoco.mjtWarning.mjWARN_BADQVEL)])

    def reset(self, theta: np.ndarray) -> None:
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[self._qadr] = theta
        mujoco.mj_kinematics(self.model, self.data)

    def set_reference(self, point: np.ndarray) -> None:
        self.data.mocap_pos[self._mocap, [0, 2]] = point

    def step(self, u: np.ndarray, nstep: int) -> None:
        d = self.data
        d.ctrl[self._act] = u
        mujoco.mj_step(self.model, d, nstep=nstep)
        mujoco.mj_kinematics(self.model, d)  # site positions for the new qpos
        if d.warning.number[self._warnings].any() or not np.isfinite(d.qpos).all():
            raise SimulationError(f"arm2 simulation unstable at t={d.time:.3f}s")

    @property
    def theta(self) -> np.ndarray:
        return self.data.qpos[self._qadr]

    @property
    def thetadot(self) -> np.ndarray:
        return self.data.qvel[self._vadr]

    @property
    def tip(self) -> np.ndarray:
        return self.data.site_xpos[self._tip, [0, 2]]


def reference_sequence(cfg: Arm2Config, rng: np.random.Generator, n: int) -> np.ndarray:
    """n reference points: random poses U[-r, r]^2 rad mapped through the forward kinematics."""
    r = cfg.reference_angle_range
    return forward_kinematics(rng.uniform(-r, r, size=(n, 2)), cfg.link_length)


class TwoLinkArmTask:
    """Plant + reference schedule + reward (no observation model).

    Reward (PAPER.md section 5): r_{t+1} = -(D + w ||thetadot_{t+1}||_2), D the distance of
    the tip after the action to the reference the action was taken for (p_ref_t), so the
    reward is a function of (s_t, a_t, s_{t+1}).
    """

    state_dim, action_dim, core_dim, frame_dim, tail_dim = 6, 2, 4, 2, 2
    action_low, action_high = -1.0, 1.0

    def __init__(self, cfg: Arm2Config, reference: str = "train"):
        if reference not in REFERENCES:
            raise ConfigError(f"unknown reference {reference!r}; choose train or eval")
        self.cfg, self.reference = cfg, reference
        self.plant = TwoLinkArmPlant(cfg)
        self.episode_steps = cfg.episode_steps
        n_refs = -(-self.episode_steps // cfg.reference_steps)
        self.eval_references = reference_sequence(
            cfg, np.random.default_rng(cfg.eval_reference_seed), n_refs)
        self.t = 0
        self.p_ref = np.zeros(2)
        self._rng: np.random.Generator | None = None

    def _next_reference(self) -> np.ndarray:
        if self.reference == "eval":
            return self.eval_references[self.t // self.cfg.reference_steps]
        return reference_sequence(self.cfg, self._rng, 1)[0]

    def reset(self, rng: np.random.Generator) -> None:
        self._rng, self.t = rng, 0
        a = self.cfg.initial_angle_range
        theta = rng.uniform(-a, a, size=2) if (a > 0 and self.reference == "train") else np.zeros(2)
        self.plant.reset(theta)
        self.p_ref = self._next_reference()
        self.plant.set_reference(self.p_ref)

    def distance(self) -> float:
        """Tip distance to the current reference."""
        tip = self.plant.tip
        return math.hypot(tip[0] - self.p_ref[0], tip[1] - self.p_ref[1])

    def step(self, u: np.ndarray) -> tuple[float, bool, bool]:
        """Apply u for one control period; returns (reward, terminated, truncated)."""
        self.plant.step(u, self.cfg.substeps)
        v = self.plant.thetadot
        reward = -(self.distance() + self.cfg.velocity_weight * math.hypot(v[0], v[1]))
        self.t += 1
        if self.t % self.cfg.reference_steps == 0 and self.t < self.episode_steps:
            self.p_ref = self._next_reference()
            self.plant.set_reference(self.p_ref)
        return float(reward), False, self.t >= self.episode_steps

    def state(self) -> np.ndarray:
        """The 6-dim internal state [theta (2), thetadot (2), p_ref (2)]."""
        return np.concatenate((self.plant.theta, self.plant.thetadot, self.p_ref))

    @property
    def control_dt(self) -> float:
        return self.cfg.control_dt

    def series(self, states: np.ndarray) -> dict[str, tuple[list[str], np.ndarray]]:
        """Time series of a state trajectory (T, 6) for plots: entity -> (names, (T, n))."""
        theta, thetadot, ref = states[:, :2], states[:, 2:4], states[:, 4:6]
        tip = forward_kinematics(theta, self.cfg.link_length)
        return {"joints/angle": (["theta_1", "theta_2"], theta),
                "joints/velocity": (["thetadot_1", "thetadot_2"], thetadot),
                "tip/x": (["x", "x_ref"], np.stack((tip[:, 0], ref[:, 0]), 1)),
                "tip/y": (["y", "y_ref"], np.stack((tip[:, 1], ref[:, 1]), 1))}

    def drawing(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The arm as a polyline base-elbow-tip (T, 3, 2) and the reference point (T, 2)."""
        l1, _ = self.cfg.link_length
        t1 = states[:, 0]
        elbow = np.stack((l1 * np.sin(t1), -l1 * np.cos(t1)), 1)
        tip = forward_kinematics(states[:, :2], self.cfg.link_length)
        return np.stack((np.zeros_like(elbow), elbow, tip), 1), states[:, 4:6].copy()

    def parts(self) -> Parts:
        theta = self.plant.theta.copy()
        return Parts(np.concatenate((theta, self.plant.thetadot)), theta, self.p_ref.copy())


def make_builders(cfg: Arm2Config) -> dict:
    """Both observation builders of the arm (Table I: 18 and 24 inputs)."""
    t = TwoLinkArmTask
    return {
        "unrelated": UnrelatedObservation(t.core_dim, t.tail_dim, cfg.n_noise),
        "redundant": RedundantObservation(t.frame_dim, t.action_dim, t.tail_dim,
                                          cfg.angle_frames, cfg.action_frames),
        "state": StateObservation(t.core_dim, t.tail_dim),
    }


class TwoLinkArm(TaskEnv):
    """Gymnasium env ``mlddpg/TwoLinkArm-v0``: obs_type in {"unrelated", "redundant"},
    reference in {"train", "eval"}; info carries the internal state, the tip and its distance."""

    def __init__(self, obs_type: str = "unrelated", reference: str = "train",
                 params: Arm2Config | None = None):
        self.cfg = params if params is not None else Arm2Config()
        self.obs_type = check_obs_type(obs_type)
        super().__init__(TwoLinkArmTask(self.cfg, reference), make_builders(self.cfg)[obs_type])

    def _info(self) -> dict:
        return super()._info() | {"tip": self.task.plant.tip.copy()}
