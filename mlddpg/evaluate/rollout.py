"""Greedy rollouts on the evaluation reference, batched over seeds (the paper's Sec. IV).

Every evaluation of a run replays the same episode: the evaluation reference is fixed and the
observation noise of o_unrelated is drawn from a stream that restarts at each evaluation, so a
learning curve measures changes of the policy only.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import torch

from mlddpg.common.seeding import numpy_rng
from mlddpg.config.params import Params
from mlddpg.envs.make import eval_episodes, make_batch, make_task
from mlddpg.learn.nets import Actor, Critic
from mlddpg.runs.curve import Measures


@dataclass(kw_only=True)
class Rollout:
    """E episodes per seed (row k * E + e: seed k's episode e); arrays are (K E, T, ...) and
    ``valid`` masks steps after the end."""

    obs: np.ndarray
    action: np.ndarray      # scaled, as the actor produced it
    control: np.ndarray     # applied to the plant (unscaled and clipped)
    reward: np.ndarray
    state: np.ndarray       # s_t before each action, plus the final one: (K E, T + 1, s)
    distance: np.ndarray    # tip/target distance after each action (NaN: the plant has none)
    valid: np.ndarray
    q: np.ndarray           # critic's Q(o_t, a_t) along the rollout
    features: np.ndarray | None = None  # learned state s = layer 1 (o_t): (K E, T, hidden)
    terminated: np.ndarray | None = None  # (K E,) the episode ended on the task's own terms
    warmup: int = 0                        # the first steps were random actions, not the policy
    q_end: np.ndarray | None = None        # (K E,) Q(o_n, pi(o_n)) after a time-limit cut, else 0
    episodes: int = 1                      # E
    clipped: np.ndarray | None = None      # (K E, T, p) the command was beyond the actuator's
                                           # limits (the plant got the clipped value)

    def lengths(self) -> np.ndarray:
        return self.valid.sum(axis=1)

    def first_episodes(self) -> Rollout:
        """Each seed's first episode only (what a recording or Fig. 4 shows)."""
        e = self.episodes
        pick = {f.name: (v[::e] if isinstance(v, np.ndarray) else v)
                for f in dataclasses.fields(self) for v in [getattr(self, f.name)]}
        return Rollout(**(pick | {"episodes": 1}))

    def time_series(self, k: int, task, bound: float) -> dict[str, tuple[list[str], np.ndarray, np.ndarray]]:
        """What a recording (and its PNG) shows of row k: entity -> (component names, values
        (m, c), control steps (m,)). The plant's series (``task.series``) over s_0 .. s_n; the
        actor's output beside the saturation bound +-b; the control that reached the plant;
        the reward, at the step it arrives; the learned state s = layer 1 (o_t) where recorded."""
        n = int(self.valid[k].sum())
        s_steps, a_steps = np.arange(n + 1), np.arange(n)
        out = {name: (list(names), np.asarray(values), s_steps)
               for name, (names, values) in task.series(self.state[k, : n + 1]).items()}
        p = self.action.shape[2]
        out["action"] = ([f"a_{i + 1}" for i in range(p)] + ["+bound", "-bound"],
                         np.concatenate((self.action[k, :n], np.full((n, 2), [bound, -bound])), 1),
                         a_steps)
        out["control"] = ([f"u_{i + 1}" for i in range(p)], self.control[k, :n], a_steps)
        out["reward"] = (["r"], self.reward[k, :n, None], a_steps + 1)
        if self.features is not None:
            f = self.features[k, :n]
            out["learned_state"] = ([f"s_{i + 1}" for i in range(f.shape[1])], f, a_steps)
        return out

    def episode_summary(self, gamma: float, bound: float) -> np.ndarray:
        """(K E, 7) rows of ``Measures`` (curve.csv's columns) over the policy's steps (after
        any warm-up).

        The realised discounted return-to-go of an episode cut by the time limit is bootstrapped
        with the critic's Q(o_n, pi(o_n)), as the critic's own target is: without it every late
        state would look overestimated by the missing tail.
        """
        out = np.zeros((len(self.reward), len(Measures._fields)))
        w = self.warmup
        for k, (r, v) in enumerate(zip(self.reward, self.valid)):
            n = int(v.sum())
            if n <= w:  # the episode ended during the warm-up: the policy never acted
                out[k] = np.nan
                continue
            g = 0.0 if self.q_end is None else float(self.q_end[k])
            togo = np.zeros(n)
            for t in range(n - 1, -1, -1):  # discounted return-to-go from every visited state
                g = r[t] + gamma * g
                togo[t] = g
            clip = np.nan if self.clipped is None else float(self.clipped[k, w:n].mean())
            ended = np.nan if self.terminated is None else float(self.terminated[k])
            out[k] = Measures(return_=r[w:n].sum(),
                              saturation_share=float((np.abs(self.action[k, w:n]) > bound).mean()),
                              final_distance=self.distance[k, n - 1], mean_q=self.q[k, w:n].mean(),
                              discounted_return=togo[w:].mean(), limit_share=clip,
                              terminated_share=ended)
        return out

    def summary(self, gamma: float, bound: float) -> np.ndarray:
        """(K, 7): each seed's mean over its E episodes of ``episode_summary``."""
        rows = self.episode_summary(gamma, bound)
        return rows.reshape(-1, self.episodes, rows.shape[1]).mean(axis=1)


@dataclass
class _Buffers:
    obs: np.ndarray
    act: np.ndarray
    ctrl: np.ndarray
    rew: np.ndarray
    dist: np.ndarray
    state: np.ndarray
    valid: np.ndarray
    current: np.ndarray
    ended: np.ndarray
    clipped: np.ndarray

    @classmethod
    def empty(cls, n: int, t_max: int, obs_dim: int, p: int, s: int) -> _Buffers:
        return cls(np.zeros((n, t_max, obs_dim), np.float32), np.zeros((n, t_max, p), np.float32),
                   np.zeros((n, t_max, p)), np.zeros((n, t_max)), np.zeros((n, t_max)),
                   np.zeros((n, t_max + 1, s)), np.zeros((n, t_max), bool),
                   np.zeros((n, obs_dim), np.float32), np.zeros(n, bool),
                   np.zeros((n, t_max, p), bool))


class Evaluator:
    """Rolls out K policies at once on K x E copies of the task (``reference='eval'``; E =
    the plant's ``eval_episodes``, 1 for the arm and the octopus).

    With ``warmup`` > 0 (the octopus generalisation test of the paper's octopus results) the
    first ``warmup`` actions are uniform random activations from the stream "eval-warmup"
    ("validation-warmup" on the validation reference, ``reference='validation'``), then
    the policy acts for the task's usual episode length.
    """

    def __init__(self, env: str, params: Params, obs_type: str, seeds: Sequence[int],
                 action_mean: np.ndarray, action_std: np.ndarray, reference: str = "eval",
                 warmup: int = 0):
        self.seeds, self.warmup = list(seeds), warmup
        # the streams' prefix: validation (`mlddpg tune`) draws its noise and warm-up of its own
        self.streams = "validation" if reference == "validation" else "eval"
        self.batch = make_batch(env, params, obs_type, len(self.seeds), reference)
        self.episodes = len(self.batch.tasks) // len(self.seeds)
        for task in self.tasks:
            task.episode_steps += warmup
        self.mean, self.std = (self._per_episode(x) for x in (action_mean, action_std))

    def _per_episode(self, x) -> np.ndarray:
        """The action scaling: (p,) for every policy, or (K, p) one per policy (a batch of
        members on their own prefixes, ``data.replay.MemberPrefixes``), as (K E, p)."""
        x = np.asarray(x, dtype=np.float64)
        return x if x.ndim == 1 else np.repeat(x, self.episodes, axis=0)

    @property
    def tasks(self) -> list:
        return self.batch.tasks

    @property
    def obs_dim(self) -> int:
        return self.batch.builders[0].dim

    def _streams(self, name: str) -> list[np.random.Generator]:
        """One generator per episode: the seed's ``name`` stream (``name/e`` for E > 1)."""
        if self.episodes == 1:
            return [numpy_rng(s, name) for s in self.seeds]
        return [numpy_rng(s, f"{name}/{e}") for s in self.seeds for e in range(self.episodes)]

    def _act(self, t: int, policy, current: torch.Tensor, warm) -> tuple[np.ndarray, np.ndarray]:
        """(scaled action a, applied control u) for every episode at step t."""
        task = self.tasks[0]
        lo, hi, p = task.action_low, task.action_high, task.action_dim
        if t < self.warmup:
            u = np.stack([g.uniform(lo, hi, p) for g in warm])
            return ((u - self.mean) / self.std).astype(np.float32), u
        a = policy(current).numpy().reshape(-1, p)
        # np.clip's values through two plain ufuncs (a third of its per-call cost here)
        return a, np.minimum(np.maximum(self.mean + self.std * a, lo), hi)

    def _masks(self, b: _Buffers, length: np.ndarray) -> None:
        """After the loop: which steps each episode reached, and where the policy's command
        mean + std a lay beyond the actuator's limits (the same arithmetic as ``_act``'s, so
        the same values; never in the random warm-up, never past an episode's end)."""
        task = self.tasks[0]
        b.valid[:] = np.arange(b.valid.shape[1]) < length[:, None]
        mean, std = (x if x.ndim == 1 else x[:, None] for x in (self.mean, self.std))
        raw = mean + std * b.act
        b.clipped[:] = ((raw < task.action_low) | (raw > task.action_high)) & b.valid[..., None]
        b.clipped[:, :self.warmup] = False

    def _run(self, policy) -> _Buffers:
        n, task = len(self.tasks), self.tasks[0]
        t_max = task.episode_steps
        b = _Buffers.empty(n, t_max, self.obs_dim, task.action_dim, task.state_dim)
        warm = self._streams(f"{self.streams}-warmup")
        b.current[:], b.state[:, 0] = self.batch.reset(self._streams(f"{self.streams}-noise"))
        current_t = torch.from_numpy(b.current).view(len(self.seeds), self.episodes, -1)  # a view
        alive, length = np.arange(n), np.full(n, t_max)
        for t in range(t_max):
            b.obs[:, t] = b.current
            b.act[:, t], b.ctrl[:, t] = a, u = self._act(t, policy, current_t, warm)
            o, r, d, s, terminated, truncated = self.batch.step(u, alive)
            rows = alive if len(alive) < n else slice(None)  # basic indexing while all run
            b.current[rows], b.rew[rows, t], b.dist[rows, t], b.state[rows, t + 1] = o, r, d, s
            over = terminated | truncated
            if over.any():
                b.ended[alive[over]] = terminated[over]
                length[alive[over]] = t + 1
                alive = alive[~over]
                if not len(alive):
                    break
        self._masks(b, length)
        return b

    def _per_seed(self, x: np.ndarray) -> torch.Tensor:
        """(K E, T, ...) -> (K, E T, ...) for a network with a leading seed axis."""
        return torch.from_numpy(x).reshape(len(self.seeds), -1, *x.shape[2:])

    @torch.no_grad()
    def rollout(self, actor: Actor, critic: Critic | None = None, features: bool = False) -> Rollout:
        was_training = actor.training
        actor.eval()
        policy = actor.greedy()
        b = self._run(policy)
        n, t_max = b.rew.shape
        q, q_end = np.zeros((n, t_max)), np.zeros(n)
        if critic is not None:
            critic_training = critic.training
            critic.eval()
            q = critic(self._per_seed(b.obs), self._per_seed(b.act)).reshape(n, t_max).numpy()
            last = torch.from_numpy(b.current).view(len(self.seeds), self.episodes, -1)  # o_n
            q_end = critic(last, policy(last)).reshape(n).numpy().astype(np.float64) * ~b.ended
            q = q.astype(np.float64)
            critic.train(critic_training)
        feats = actor.state(self._per_seed(b.obs)).reshape(n, t_max, -1).numpy() if features else None
        actor.train(was_training)
        return Rollout(obs=b.obs, action=b.act, control=b.ctrl, reward=b.rew, state=b.state,
                       distance=b.dist, valid=b.valid, q=q, features=feats, terminated=b.ended,
                       warmup=self.warmup, q_end=q_end, episodes=self.episodes, clipped=b.clipped)


def zero_action_return(env: str, params: Params) -> float:
    """Undiscounted return of the task's rest action (u = 0 on the arm and the octopus, the
    centre of the action range elsewhere) on the evaluation episodes: the do-nothing baseline,
    averaged over the evaluation's episodes."""
    total, n = 0.0, eval_episodes(env, params)
    for e in range(n):
        task = make_task(env, params, "eval", e)
        task.reset(numpy_rng(0, "eval-noise"))
        done = False
        while not done:
            r, terminated, truncated = task.step(np.asarray(task.rest_action, dtype=np.float64))
            total, done = total + r, terminated or truncated
    return total / n
