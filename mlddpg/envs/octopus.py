"""The octopus arm of docs/plants.md (the paper's ref. [23]) in MuJoCo, as a task and a Gymnasium env.

13 node pairs (pair 0 the fixed base) form 12 compartments; each compartment has a dorsal
(upper edge), a transversal (its distal upper-lower pair) and a ventral (lower edge) muscle.
The muscles are MuJoCo spatial tendons with a dead-band spring (passive part) and an actuator
whose gain grows with length (active part); the area-preserving pressure, the anisotropic
quadratic drag and the surface-dependent gravity are passive forces computed by a compiled
(numba) kernel from MuJoCo's passive-force callback. RK4, step 0.2, 25 sub-steps per action.

Coordinates: MuJoCo's x-z plane, called (x, y) as in the simulator; the arm lies along +x.
"""

from __future__ import annotations

from importlib import resources

import mujoco
import numba
import numpy as np

from mlddpg.common.errors import ConfigError, SimulationError
from mlddpg.config.plant_constants import OctopusConfig
from mlddpg.envs.as_gym import TaskEnv, check_obs_type, constants
from mlddpg.envs.observations import (
    Parts,
    RedundantObservation,
    StateObservation,
    UnrelatedObservation,
)
from mlddpg.envs.task import ConfiguredExploration

ASSET = "octopus.xml"

# --- the simulator's constants (docs/plants.md#the-octopus-arm, tagged "found"), in one place -------
# Sources (each row of docs/plants.md names its file): btanner/rl-competition,
# 2008/private/environments/OctopusArm/src/Octopus/ and private/environments/OctopusArm/src/Octopus/;
# the values of the muscle, drag and surface constants: mrugacz95/octopus-arm-rl, tests_hard/test_0.000.xml.
N_PAIRS = 13                       # node pairs; pair 0 is the fixed base
N_COMP = N_PAIRS - 1               # compartments
MUSCLES = ("dorsal", "transversal", "ventral")   # action order within a compartment
PAIR_MASS = (1.0, 0.990, 0.980, 0.971, 0.962, 0.952, 0.843, 0.835, 0.826, 0.817, 0.709, 0.701,
             0.793)                # per pair, each of its two nodes
C_ACTIVE, C_PASSIVE, C_DAMPING = 0.1, 0.05, 0.3   # damping |c_damping| (resists dL/dt)
DEAD_BAND = 0.4                    # no muscle force below 0.4 L0
WIDTH = 1.0                        # w in the longitudinal K = 0.5 c w^2 / L0
PRESSURE = 10.0                    # |f| = sqrt(PRESSURE * | |A| - |A0| |)
DRAG_TANGENTIAL, DRAG_NORMAL = 0.2, 1.0
GRAVITY = 0.01                     # gravity 0.01 m, cancelled by buoyancy below the surface
SURFACE = 5.0
TIMESTEP, SUBSTEPS = 0.2, 25       # RK4 (a step >= 0.5 diverges)
TOUCH_BONUS = 2.0                  # B


def _node_names() -> list[str]:
    """The 24 free nodes in state order: upper 1..12, then lower 1..12."""
    return [f"{side}_{i}" for side in ("upper", "lower") for i in range(1, N_PAIRS)]


def _muscle_coefficients(kind: str, rest_length: float) -> tuple[float, float, float]:
    """(K_active, K_passive, K_damping) of one muscle: longitudinal K = 0.5 c w^2 / L0,
    transversal K = c L0."""
    scale = rest_length if kind == "transversal" else 0.5 * WIDTH**2 / rest_length
    return C_ACTIVE * scale, C_PASSIVE * scale, C_DAMPING * scale


def build_model(cfg: OctopusConfig) -> mujoco.MjModel:
    """Generate the arm from assets/octopus.xml: nodes, muscles (tendon + actuator), food."""
    xml = resources.files("mlddpg.envs").joinpath("assets", ASSET).read_text()
    spec = mujoco.MjSpec.from_string(xml)
    spec.option.timestep = TIMESTEP
    spec.site("food").pos = [cfg.food[0], 0.0, cfg.food[1]]
    for i in range(1, N_PAIRS):
        for side, y in (("upper", 1.0), ("lower", 0.0)):
            name = f"{side}_{i}"
            body = spec.worldbody.add_body(name=name, pos=[float(i), 0.0, y])
            body.explicitinertial = True
            body.mass = PAIR_MASS[i]
            body.inertia = [1e-3, 1e-3, 1e-3]
            body.add_joint(name=f"{name}_x", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1, 0, 0], ref=float(i))
            body.add_joint(name=f"{name}_y", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, 1], ref=y)
            body.add_site(name=name, pos=[0, 0, 0])
    for i in range(1, N_PAIRS):
        ends = {"dorsal": (f"upper_{i - 1}", f"upper_{i}"), "transversal": (f"upper_{i}", f"lower_{i}"),
                "ventral": (f"lower_{i - 1}", f"lower_{i}")}
        for kind in MUSCLES:
            rest = 1.0  # the rest geometry is unit squares
            ka, kp, kd = _muscle_coefficients(kind, rest)
            tendon = spec.add_tendon(name=f"{kind}_{i}")
            for site in ends[kind]:
                tendon.wrap_site(site)
            # passive: F = K_p (L / L0 - 0.4) beyond the dead band, as a spring of stiffness K_p / L0
            tendon.stiffness = [kp / rest, 0.0, 0.0]
            tendon.springlength = [0.0, DEAD_BAND * rest]
            tendon.damping = [kd, 0.0, 0.0]
            # active: F = K_a a (L / L0 - 0.4), contracting (negative along the tendon), none below 0.4 L0
            act = spec.add_actuator(name=f"{kind}_{i}", target=f"{kind}_{i}",
                                    trntype=mujoco.mjtTrn.mjTRN_TENDON)
            act.gaintype = mujoco.mjtGain.mjGAIN_AFFINE
            act.gainprm[:3] = [DEAD_BAND * ka, -ka / rest, 0.0]
            act.biastype = mujoco.mjtBias.mjBIAS_NONE
            act.ctrllimited, act.ctrlrange = True, [0.0, 1.0]
            act.forcelimited, act.forcerange = True, [-1e10, 0.0]
    return spec.compile()


@numba.njit(cache=True)
def _positions(qpos, jx, jy):
    """(13, 2, 2) node positions [pair, upper/lower, xy], base pair included."""
    p = np.zeros((N_PAIRS, 2, 2))
    p[0, 0, 1] = 1.0
    for n in range(2 * N_COMP):
        i, s = n % N_COMP + 1, n // N_COMP
        p[i, s, 0], p[i, s, 1] = qpos[jx[n]], qpos[jy[n]]
    return p


@numba.njit(cache=True)
def _areas(p):
    """Signed areas of the 12 compartments (counter-clockwise lower-lower-upper-upper > 0)."""
    a = np.zeros(N_COMP)
    for c in range(N_COMP):
        q = ((p[c, 1, 0], p[c, 1, 1]), (p[c + 1, 1, 0], p[c + 1, 1, 1]),
             (p[c + 1, 0, 0], p[c + 1, 0, 1]), (p[c, 0, 0], p[c, 0, 1]))
        s = 0.0
        for k in range(4):
            s += q[k][0] * q[(k + 1) % 4][1] - q[(k + 1) % 4][0] * q[k][1]
        a[c] = 0.5 * s
    return a


@numba.njit(cache=True)
def _passive(qpos, qvel, qfrc, jx, jy, dx, dy, mass, area0):
    """Add pressure, drag and gravity/buoyancy to qfrc (docs/plants.md#the-octopus-arm)."""
    p = _positions(qpos, jx, jy)
    f = np.zeros((N_PAIRS, 2, 2))
    area = _areas(p)
    # pressure: each compartment pushes its four corners along the sum of the outward normals
    # of the two edges meeting there (edge vectors turned clockwise, so each as long as its
    # edge), |f| = sqrt(PRESSURE | |A| - |A0| |), outwards when compressed
    for c in range(N_COMP):
        d = abs(area[c]) - abs(area0[c])
        mag = np.sqrt(PRESSURE * abs(d)) * (1.0 if d < 0 else -1.0)
        idx = ((c, 1), (c + 1, 1), (c + 1, 0), (c, 0))  # counter-clockwise
        for k in range(4):
            i0, s0 = idx[(k + 3) % 4]
            i1, s1 = idx[k]
            i2, s2 = idx[(k + 1) % 4]
            # e1 + e2 = (p1 - p0) + (p2 - p1) = p2 - p0; its clockwise turn is the normal sum
            ex, ey = p[i2, s2, 0] - p[i0, s0, 0], p[i2, s2, 1] - p[i0, s0, 1]
            f[i1, s1, 0] += mag * ey
            f[i1, s1, 1] -= mag * ex
    # drag, quadratic, split about the axis from the previous node on the same side; gravity
    for n in range(2 * N_COMP):
        i, s = n % N_COMP + 1, n // N_COMP
        ax, ay = p[i, s, 0] - p[i - 1, s, 0], p[i, s, 1] - p[i - 1, s, 1]
        la = np.sqrt(ax * ax + ay * ay) + 1e-12
        ax, ay = ax / la, ay / la
        vx, vy = qvel[dx[n]], qvel[dy[n]]
        vt = vx * ax + vy * ay
        tx, ty = vt * ax, vt * ay
        nx, ny = vx - tx, vy - ty
        st, sn = np.sqrt(tx * tx + ty * ty), np.sqrt(nx * nx + ny * ny)
        fx = -DRAG_TANGENTIAL * st * tx - DRAG_NORMAL * sn * nx
        fy = -DRAG_TANGENTIAL * st * ty - DRAG_NORMAL * sn * ny
        if p[i, s, 1] > SURFACE:
            fy -= GRAVITY * mass[i]
        qfrc[dx[n]] += f[i, s, 0] + fx
        qfrc[dy[n]] += f[i, s, 1] + fy


# MuJoCo has one passive callback per process. It is installed only while an octopus steps
# (another model compiled or stepped meanwhile must not see it: MuJoCo would call it on a
# model under compilation, which Python cannot wrap) and dispatches on the model's address.
_KERNELS: dict[int, tuple] = {}


def _callback(m, d) -> None:
    args = _KERNELS.get(m._address)
    if args is not None:
        _passive(d.qpos, d.qvel, d.qfrc_passive, *args)


class OctopusPlant:
    """Model and data of the arm; nodes and muscles are found by name."""

    def __init__(self, cfg: OctopusConfig):
        self.cfg = cfg
        self.model = build_model(cfg)
        self.data = mujoco.MjData(self.model)
        m = self.model
        nodes = _node_names()
        self._jx = np.array([m.joint(f"{n}_x").qposadr[0] for n in nodes])
        self._jy = np.array([m.joint(f"{n}_y").qposadr[0] for n in nodes])
        self._dx = np.array([m.joint(f"{n}_x").dofadr[0] for n in nodes])
        self._dy = np.array([m.joint(f"{n}_y").dofadr[0] for n in nodes])
        self._act = np.array([m.actuator(f"{k}_{i}").id for i in range(1, N_PAIRS) for k in MUSCLES])
        self._food = m.site("food").id
        self.reset()
        area0 = _areas(self.positions())
        _KERNELS[m._address] = (self._jx, self._jy, self._dx, self._dy, np.array(PAIR_MASS), area0)
        self._warnings = [mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQPOS,
                          mujoco.mjtWarning.mjWARN_BADQVEL, mujoco.mjtWarning.mjWARN_BADCTRL]

    def __del__(self):
        model = getattr(self, "model", None)
        if model is not None and _KERNELS is not None:   # None at interpreter shutdown
            _KERNELS.pop(model._address, None)

    def reset(self) -> None:
        """The straight arm at rest."""
        mujoco.mj_resetData(self.model, self.data)
        mujoco.mj_kinematics(self.model, self.data)

    def step(self, u: np.ndarray) -> None:
        d = self.data
        d.ctrl[self._act] = u
        mujoco.set_mjcb_passive(_callback)
        try:
            mujoco.mj_step(self.model, d, nstep=SUBSTEPS)
        finally:
            mujoco.set_mjcb_passive(None)
        if any(d.warning[w].number for w in self._warnings) or not (
                np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all()):
            raise SimulationError(f"octopus simulation unstable at t={d.time:.1f} (MuJoCo warnings "
                                  f"{[int(d.warning[w].number) for w in self._warnings]})")

    def positions(self) -> np.ndarray:
        return _positions(self.data.qpos, self._jx, self._jy)

    def state(self) -> np.ndarray:
        """96: upper nodes 1..12 then lower nodes 1..12, each (x, y, xdot, ydot)."""
        q, v = self.data.qpos, self.data.qvel
        return np.stack((q[self._jx], q[self._jy], v[self._dx], v[self._dy]), 1).ravel()

    @property
    def food(self) -> np.ndarray:
        return np.asarray(self.cfg.food, dtype=np.float64)


def compartments(p: np.ndarray) -> np.ndarray:
    """(12, 4, 2) quadrilaterals lower_{c-1}, lower_c, upper_c, upper_{c-1} from (13, 2, 2)."""
    return np.stack((p[:-1, 1], p[1:, 1], p[1:, 0], p[:-1, 0]), 1)


def inside(point: np.ndarray, quads: np.ndarray) -> np.ndarray:
    """Whether ``point`` lies inside each quadrilateral (crossing-number test)."""
    a, b = quads, np.roll(quads, -1, axis=1)
    x, y = point
    crosses = (a[..., 1] > y) != (b[..., 1] > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xi = a[..., 0] + (y - a[..., 1]) * (b[..., 0] - a[..., 0]) / (b[..., 1] - a[..., 1])
    return ((crosses & (x < xi)).sum(axis=1) % 2) == 1


class OctopusTask(ConfiguredExploration):
    """Plant + food + reward: r = (B - 2) - D, D the distance from the food to the nearest
    compartment centre, B = 2 when the food lies inside a compartment (which ends the episode).
    ``reference`` "train" gives data episodes of ``episode_actions``, "eval" ``eval_actions``;
    "validation" is "eval" (the octopus has one start and one food; `mlddpg tune` validates
    after a random excitation of its own, ``validation_warmup``)."""

    state_dim, action_dim, core_dim, frame_dim, tail_dim = 96, 36, 96, 50, 0
    action_low, action_high = 0.0, 1.0

    def __init__(self, cfg: OctopusConfig, reference: str = "train"):
        if reference not in ("train", "eval", "validation"):
            raise ConfigError(f"unknown reference {reference!r}; choose train, eval or validation")
        self.cfg, self.reference = cfg, reference
        self.plant = OctopusPlant(cfg)
        self.episode_steps = cfg.episode_actions if reference == "train" else cfg.eval_actions
        self.t, self.touched = 0, False
        self._distance = self._measure()[0]

    @property
    def control_dt(self) -> float:
        return self.cfg.control_dt

    def reset(self, rng: np.random.Generator) -> None:
        self.plant.reset()
        self.t, self.touched = 0, False
        self._distance = self._measure()[0]

    def _measure(self) -> tuple[float, bool]:
        """(D, touched) of the current pose: nearest compartment centre, food inside a quad."""
        quads = compartments(self.plant.positions())
        d = float(np.linalg.norm(quads.mean(axis=1) - self.plant.food, axis=1).min())
        return d, bool(inside(self.plant.food, quads).any())

    def distance(self) -> float:
        """D after the last reset or step (the plant moves only there)."""
        return self._distance

    def step(self, u: np.ndarray) -> tuple[float, bool, bool]:
        """Apply activations u in [0, 1]^36 for one action; (reward, terminated, truncated)."""
        self.plant.step(np.clip(u, 0.0, 1.0))
        d, self.touched = self._measure()
        self._distance = d
        self.t += 1
        reward = (TOUCH_BONUS if self.touched else 0.0) - 2.0 - d
        return reward, self.touched, (not self.touched) and self.t >= self.episode_steps

    def state(self) -> np.ndarray:
        return self.plant.state()

    def parts(self) -> Parts:
        """core = the state; frame q = [base angle, base angular velocity (both 0: the base is
        fixed), 24 node positions]; no tail (the food is fixed)."""
        s = self.plant.state().reshape(24, 4)
        frame = np.concatenate(([0.0, 0.0], s[:, :2].ravel()))
        return Parts(s.ravel(), frame, np.zeros(0))

    def series(self, states: np.ndarray) -> dict[str, tuple[list[str], np.ndarray]]:
        """Tip (centre of the last pair) beside the food, and the x positions of the nodes."""
        s = states.reshape(len(states), 24, 4)
        tip = 0.5 * (s[:, 11, :2] + s[:, 23, :2])
        food = np.broadcast_to(self.plant.food, tip.shape)
        return {"tip/x": (["x", "x_food"], np.stack((tip[:, 0], food[:, 0]), 1)),
                "tip/y": (["y", "y_food"], np.stack((tip[:, 1], food[:, 1]), 1)),
                "nodes/upper_y": ([f"upper_{i}" for i in range(1, N_PAIRS)], s[:, :12, 1]),
                "nodes/lower_y": ([f"lower_{i}" for i in range(1, N_PAIRS)], s[:, 12:, 1])}

    def drawing(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Outline base-upper-...-tip-...-lower-base (T, 26, 2) and the food (T, 2)."""
        s = states.reshape(len(states), 24, 4)[..., :2]
        base_u = np.broadcast_to([0.0, 1.0], (len(s), 1, 2))
        base_l = np.broadcast_to([0.0, 0.0], (len(s), 1, 2))
        outline = np.concatenate((base_u, s[:, :12], s[:, 12:][:, ::-1], base_l), 1)
        return outline, np.broadcast_to(self.plant.food, (len(s), 2)).copy()


def make_task(cfg, reference: str = "train", episode: int = 0) -> OctopusTask:
    """The task; ``episode`` is unused: one fixed evaluation reference."""
    return OctopusTask(cfg, reference)


def make_builders(cfg: OctopusConfig) -> dict:
    """Both observation builders of the octopus (Table I: 192 and 308 inputs)."""
    t = OctopusTask
    return {
        "unrelated": UnrelatedObservation(t.core_dim, t.tail_dim, cfg.n_noise),
        "redundant": RedundantObservation(t.frame_dim, t.action_dim, t.tail_dim, cfg.frames,
                                          cfg.action_frames),
        "state": StateObservation(t.core_dim, t.tail_dim),
    }


class OctopusArm(TaskEnv):
    """Gymnasium env ``mlddpg/OctopusArm-v0``: obs_type in {"unrelated", "redundant", "state"},
    reference in {"train", "eval"}, params the constants (an ``OctopusConfig`` or its mapping);
    actions in [0, 1]^36 ordered per compartment (dorsal, transversal, ventral) from base to
    tip; info["state"] is the 96-dim internal state."""

    def __init__(self, obs_type: str = "unrelated", reference: str = "train",
                 params: OctopusConfig | dict | None = None, render_mode: str | None = None):
        self.cfg = constants(OctopusConfig, params)
        self.obs_type = check_obs_type(obs_type)
        super().__init__(OctopusTask(self.cfg, reference), make_builders(self.cfg)[obs_type],
                         render_mode)

    def _info(self) -> dict:
        return super()._info() | {"touched": self.task.touched}
