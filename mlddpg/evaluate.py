"""Greedy rollouts on the evaluation reference, batched over seeds (PAPER.md section 4).

Every evaluation of a run replays the same episode: the evaluation reference is fixed and the
observation noise of o_unrelated is drawn from a stream that restarts at each evaluation, so a
learning curve measures changes of the policy only.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import torch

from mlddpg.config import Params
from mlddpg.envs import make_builders, make_task
from mlddpg.nets import Actor, Critic
from mlddpg.seeding import numpy_rng

CURVE_COLUMNS = ("return", "saturation_share", "final_distance", "mean_q", "discounted_return")


@dataclass
class Rollout:
    """One episode per seed; arrays are (K, T, ...) and ``valid`` masks steps after the end."""

    obs: np.ndarray
    action: np.ndarray      # scaled, as the actor produced it
    control: np.ndarray     # applied to the plant (unscaled and clipped)
    reward: np.ndarray
    state: np.ndarray       # s_t before each action, plus the final one: (K, T + 1, s)
    distance: np.ndarray    # tip/target distance after each action
    valid: np.ndarray
    q: np.ndarray           # critic's Q(o_t, a_t) along the rollout

    def summary(self, gamma: float, bound: float) -> np.ndarray:
        """(K, 5) rows of CURVE_COLUMNS."""
        out = np.zeros((len(self.reward), len(CURVE_COLUMNS)))
        for k, (r, v) in enumerate(zip(self.reward, self.valid)):
            n = int(v.sum())
            g, togo = 0.0, np.zeros(n)
            for t in range(n - 1, -1, -1):  # discounted return-to-go from every visited state
                g = r[t] + gamma * g
                togo[t] = g
            out[k] = (r[:n].sum(), float((np.abs(self.action[k, :n]) > bound).mean()),
                      self.distance[k, n - 1], self.q[k, :n].mean(), togo.mean())
        return out


class Evaluator:
    """Rolls out K policies at once on K copies of the task (``reference='eval'``)."""

    def __init__(self, env: str, params: Params, obs_type: str, seeds: Sequence[int],
                 action_mean: np.ndarray, action_std: np.ndarray, reference: str = "eval"):
        self.seeds = list(seeds)
        self.tasks = [make_task(env, params, reference) for _ in self.seeds]
        self.builders = [make_builders(env, params)[obs_type] for _ in self.seeds]
        self.mean = np.asarray(action_mean, dtype=np.float64)
        self.std = np.asarray(action_std, dtype=np.float64)

    @torch.no_grad()
    def rollout(self, actor: Actor, critic: Critic | None = None) -> Rollout:
        was_training = actor.training
        actor.eval()
        k, tasks, builders = len(self.seeds), self.tasks, self.builders
        t_max, p = tasks[0].episode_steps, tasks[0].action_dim
        lo, hi = tasks[0].action_low, tasks[0].action_high
        obs = np.zeros((k, t_max, builders[0].dim), np.float32)
        act = np.zeros((k, t_max, p), np.float32)
        ctrl = np.zeros((k, t_max, p))
        rew, dist = np.zeros((k, t_max)), np.zeros((k, t_max))
        state = np.zeros((k, t_max + 1, tasks[0].state_dim))
        valid = np.zeros((k, t_max), bool)
        current = np.zeros((k, builders[0].dim), np.float32)
        for i, (seed, task, b) in enumerate(zip(self.seeds, tasks, builders)):
            rng = numpy_rng(seed, "eval-noise")
            task.reset(rng)
            current[i] = b.reset(task.parts(), rng)
            state[i, 0] = task.state()
        alive = np.ones(k, bool)
        for t in range(t_max):
            obs[:, t] = current
            a = actor(torch.from_numpy(current).unsqueeze(1)).squeeze(1).numpy()
            act[:, t] = a
            u = np.clip(self.mean + self.std * a, lo, hi)
            ctrl[:, t] = u
            for i in np.flatnonzero(alive):
                task = tasks[i]
                r, terminated, truncated = task.step(u[i])
                rew[i, t], dist[i, t], valid[i, t] = r, task.distance(), True
                current[i] = builders[i].step(task.parts(), u[i])
                state[i, t + 1] = task.state()
                alive[i] = not (terminated or truncated)
            if not alive.any():
                break
        q = np.zeros((k, t_max))
        if critic is not None:
            critic_training = critic.training
            critic.eval()
            q = critic(torch.from_numpy(obs), torch.from_numpy(act)).numpy().astype(np.float64)
            critic.train(critic_training)
        actor.train(was_training)
        return Rollout(obs, act, ctrl, rew, state, dist, valid, q)
