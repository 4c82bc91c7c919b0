"""The 2-link arm of docs/plants.md (the paper's ref. [17]) in MuJoCo, as a task and a Gymnasium env.

Coordinates: the arm moves in MuJoCo's x-z plane. We call the planar coordinates (x, y) with
y = MuJoCo's z (up). theta_1 is measured from hanging straight down, theta_2 relative to link 1,
so the tip is at (l1 sin t1 + l2 sin(t1 + t2), -l1 cos t1 - l2 cos(t1 + t2)).
"""

from __future__ import annotations

from importlib import resources

import mujoco
import numpy as np

from mlddpg.common.errors import ConfigError, SimulationError
from mlddpg.config.plant_constants import Arm2Config
from mlddpg.envs.as_gym import TaskEnv, check_obs_type, constants
from mlddpg.envs.batch import SeedBatch
from mlddpg.envs.observations import (
    Parts,
    RedundantObservation,
    RowsAhead,
    StateObservation,
    UnrelatedObservation,
)
from mlddpg.envs.task import ConfiguredExploration

ASSET = "arm2.xml"
JOINTS = ("shoulder", "elbow")
ACTUATORS = ("shoulder_motor", "elbow_motor")
REFERENCES = ("train", "eval", "validation")
FIXED = ("eval", "validation")   # references whose targets are one fixed sequence (their own seeds)


def _as_slice(index: np.ndarray):
    """A slice equal to the index array where it is a contiguous run, else the array."""
    lo = int(index[0])
    return slice(lo, lo + len(index)) if np.array_equal(index, np.arange(lo, lo + len(index))) \
        else index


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
        self._warnings = (int(mujoco.mjtWarning.mjWARN_BADQACC),
                          int(mujoco.mjtWarning.mjWARN_BADQPOS),
                          int(mujoco.mjtWarning.mjWARN_BADQVEL),
                          int(mujoco.mjtWarning.mjWARN_BADCTRL))  # MuJoCo zeroes a NaN control
        # Views into MjData, made once (the per-step reads are the evaluation's hot path), and
        # the joints' and actuators' addresses as slices where they are contiguous (they are in
        # arm2.xml).
        d = self.data
        self._qpos, self._qvel, self._ctrl = d.qpos, d.qvel, d.ctrl
        self._xpos = d.site_xpos[self._tip]
        self._warn = d.warning.number
        self._qsl, self._vsl = _as_slice(self._qadr), _as_slice(self._vadr)
        self._asl = _as_slice(self._act)

    def reset(self, theta: np.ndarray) -> None:
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[self._qadr] = theta
        mujoco.mj_kinematics(self.model, self.data)

    def set_reference(self, point: np.ndarray) -> None:
        self.data.mocap_pos[self._mocap, [0, 2]] = point

    def step(self, u: np.ndarray, nstep: int) -> None:
        d, warn = self.data, self._warn
        self._ctrl[self._asl] = u
        mujoco.mj_step(self.model, d, nstep=nstep)
        mujoco.mj_kinematics(self.model, d)  # site positions for the new qpos
        w = self._warnings  # MuJoCo checks qpos, qvel and qacc for NaN / huge values itself
        if warn[w[0]] or warn[w[1]] or warn[w[2]] or warn[w[3]]:
            raise SimulationError(f"arm2 simulation unstable at t={d.time:.3f}s")

    @property
    def theta(self) -> np.ndarray:
        return self._qpos[self._qsl].copy()

    @property
    def thetadot(self) -> np.ndarray:
        return self._qvel[self._vsl].copy()

    def read(self, out: np.ndarray) -> None:
        """out[:] = [theta (2), thetadot (2), tip (2)], without temporaries."""
        out[0:2] = self._qpos[self._qsl]
        out[2:4] = self._qvel[self._vsl]
        out[4] = self._xpos[0]
        out[5] = self._xpos[2]

    @property
    def tip(self) -> np.ndarray:
        return self._xpos[[0, 2]]


def tip_distance(tip: np.ndarray, p_ref: np.ndarray) -> np.ndarray:
    """D = ||tip - p_ref||_2 over the last axis (x, y)."""
    return np.hypot(tip[..., 0] - p_ref[..., 0], tip[..., 1] - p_ref[..., 1])


def reward_terms(tip: np.ndarray, p_ref: np.ndarray, thetadot: np.ndarray,
                 w: float) -> tuple[np.ndarray, np.ndarray]:
    """(D, r) with r_{t+1} = -(D + w ||thetadot_{t+1}||_2) over (..., 2)
    (docs/plants.md#the-2-link-arm)."""
    d = tip_distance(tip, p_ref)
    return d, -(d + w * np.hypot(thetadot[..., 0], thetadot[..., 1]))


def reference_sequence(cfg: Arm2Config, rng: np.random.Generator, n: int) -> np.ndarray:
    """n reference points: random poses U[-r, r]^2 rad mapped through the forward kinematics."""
    r = cfg.reference_angle_range
    return forward_kinematics(rng.uniform(-r, r, size=(n, 2)), cfg.link_length)


class TwoLinkArmTask(ConfiguredExploration):
    """Plant + reference schedule + reward (no observation model).

    Reward (docs/plants.md#the-2-link-arm): r_{t+1} = -(D + w ||thetadot_{t+1}||_2), D the distance of
    the tip after the action to the reference the action was taken for (p_ref_t), so the
    reward is a function of (s_t, a_t, s_{t+1}).
    """

    state_dim, action_dim, core_dim, frame_dim, tail_dim = 6, 2, 4, 2, 2
    action_low, action_high = -1.0, 1.0

    def __init__(self, cfg: Arm2Config, reference: str = "train"):
        if reference not in REFERENCES:
            raise ConfigError(f"unknown reference {reference!r}; choose train, eval or validation")
        self.cfg, self.reference = cfg, reference
        self.plant = TwoLinkArmPlant(cfg)
        self.episode_steps = cfg.episode_steps
        # the schedule's counts once (each a division and a rounding of the config's)
        self.substeps, self.reference_steps = cfg.substeps, cfg.reference_steps
        n_refs = -(-self.episode_steps // cfg.reference_steps)
        seed = cfg.validation_reference_seed if reference == "validation" else cfg.eval_reference_seed
        self.eval_references = reference_sequence(cfg, np.random.default_rng(seed), n_refs)
        self.t = 0
        self.p_ref = np.zeros(2)
        self._distance = 0.0
        self._rng: np.random.Generator | None = None

    def _next_reference(self) -> np.ndarray:
        if self.reference in FIXED:
            return self.eval_references[self.t // self.reference_steps]
        return reference_sequence(self.cfg, self._rng, 1)[0]

    def reset(self, rng: np.random.Generator) -> None:
        self._rng, self.t = rng, 0
        a = self.cfg.initial_angle_range
        theta = rng.uniform(-a, a, size=2) if (a > 0 and self.reference == "train") else np.zeros(2)
        self.plant.reset(theta)
        self.p_ref = self._next_reference()
        self.plant.set_reference(self.p_ref)
        self._distance = self._measure()

    def _measure(self) -> float:
        return float(tip_distance(self.plant.tip, self.p_ref))

    def distance(self) -> float:
        """Tip distance to the current reference (measured once per reset/step)."""
        return self._distance

    def step(self, u: np.ndarray) -> tuple[float, bool, bool]:
        """Apply u for one control period; returns (reward, terminated, truncated)."""
        self.plant.step(u, self.substeps)
        d, reward = reward_terms(self.plant.tip, self.p_ref, self.plant.thetadot,
                                 self.cfg.velocity_weight)
        self._distance = float(d)
        if self._advance():
            self._distance = self._measure()
        return float(reward), False, self.t >= self.episode_steps

    def _advance(self) -> bool:
        """Count the step; move to the next reference every reference period (True then)."""
        self.t += 1
        if self.t % self.reference_steps == 0 and self.t < self.episode_steps:
            self.p_ref = self._next_reference()
            self.plant.set_reference(self.p_ref)
            return True
        return False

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
        theta = self.plant.theta  # a copy (fancy indexing)
        return Parts(np.concatenate((theta, self.plant.thetadot)), theta, self.p_ref.copy())


class TwoLinkArmBatch(SeedBatch):
    """K arms with one batched observation builder: MuJoCo steps each arm, everything after
    it (reward, reference schedule, observation) is one vectorised computation over the K rows.
    Every arm episode has the same length, so all K rows are stepped every time. The batch
    returns D itself; its tasks keep the plant and the reference schedule, not ``distance()``."""

    def __init__(self, tasks: list[TwoLinkArmTask], builder):
        super().__init__(tasks, [builder] * len(tasks))
        self.builder = builder
        self.w = tasks[0].cfg.velocity_weight
        self.p_ref = np.zeros((len(tasks), 2))

    def _observe(self, step, arg, buf: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """From ``buf``, every arm's [theta, thetadot, tip] (K, 6): the observation built with
        ``step`` (the builder's reset or step); returns (obs, state, tip)."""
        core = buf[:, 0:4]  # the builders copy what they keep
        obs = step(Parts(core, buf[:, 0:2], self.p_ref), arg)
        return obs, np.concatenate((core, self.p_ref), axis=1), buf[:, 4:6]

    def _references(self) -> None:
        self.p_ref = np.stack([t.p_ref for t in self.tasks])

    def reset(self, rngs):
        rngs = list(rngs)
        for task, rng in zip(self.tasks, rngs):
            task.reset(rng)
        self._references()
        # on the evaluation reference the tasks never draw again: the noise may read ahead
        noise = RowsAhead(rngs) if all(t.reference in FIXED for t in self.tasks) else rngs
        buf = np.empty((len(self.tasks), 6))
        for task, row in zip(self.tasks, buf):
            task.plant.read(row)
        obs, state, _ = self._observe(self.builder.reset, noise, buf)
        return obs, state

    def step(self, u: np.ndarray, rows):
        k = len(self.tasks)
        if len(rows) != k:
            raise ValueError("TwoLinkArmBatch steps all of its arms (equal episode lengths)")
        p_ref = self.p_ref  # the reference the action was taken for
        buf, new_reference = np.empty((k, 6)), False
        for task, uk, row in zip(self.tasks, u, buf):  # one pass per arm: step, read, count
            task.plant.step(uk, task.substeps)
            task.plant.read(row)
            new_reference |= task._advance()
        if new_reference:
            self._references()
        obs, state, tip = self._observe(self.builder.step, u, buf)
        d, r = reward_terms(tip, p_ref, state[:, 2:4], self.w)
        if self.p_ref is not p_ref:  # a new reference: D measures to it
            d = tip_distance(tip, self.p_ref)
        first = self.tasks[0]  # every arm is at the same step
        return obs, r, d, state, np.zeros(k, bool), np.full(k, first.t >= first.episode_steps)


def make_task(cfg, reference: str = "train", episode: int = 0) -> TwoLinkArmTask:
    """The task; ``episode`` is unused: one fixed evaluation reference."""
    return TwoLinkArmTask(cfg, reference)


def make_batch(tasks, builder) -> TwoLinkArmBatch:
    return TwoLinkArmBatch(tasks, builder)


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
    """Gymnasium env ``mlddpg/TwoLinkArm-v0``: obs_type in {"unrelated", "redundant", "state"},
    reference in {"train", "eval"}, params the plant's constants (an ``Arm2Config`` or its
    mapping); info carries the internal state, the tip and its distance."""

    def __init__(self, obs_type: str = "unrelated", reference: str = "train",
                 params: Arm2Config | dict | None = None, render_mode: str | None = None):
        self.cfg = constants(Arm2Config, params)
        self.obs_type = check_obs_type(obs_type)
        super().__init__(TwoLinkArmTask(self.cfg, reference), make_builders(self.cfg)[obs_type],
                         render_mode)

    def _info(self) -> dict:
        return super()._info() | {"tip": self.task.plant.tip.copy()}
