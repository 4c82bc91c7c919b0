"""An online run's data, seed by seed, and its collection: each seed's transitions in the ERD's
layout (``SeedData``, so a run's data is an ERD that `mlddpg pretrain` and `train` read), and K
tasks stepped with the actor's actions plus OU exploration noise in the actuator's units
(``Collector``). Every random draw comes from the seed's named streams ("online-task",
"online-noise/<obs>", "online-ou"); ``learn.online_learning`` learns from them.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import torch

from mlddpg.common.noise import OUNoise, for_range
from mlddpg.common.seeding import numpy_rng
from mlddpg.config.observation_types import OBS_TYPES
from mlddpg.data.erd import ERD, array_fields, finish
from mlddpg.data.replay import Batch, as_f32


class SeedData:
    """K growing ERDs of equal length n (one transition per seed per step): arrays (K, cap, ...)."""

    def __init__(self, meta: dict, seeds: Sequence[int], capacity: int):
        self.meta, self.seeds, self.n = meta, list(seeds), 0
        k = len(self.seeds)
        self.arrays = {name: np.zeros((k, capacity, *shape), dtype)
                       for name, (dtype, shape) in array_fields(meta).items()}

    @classmethod
    def from_erds(cls, erds: Sequence[ERD], seeds: Sequence[int], capacity: int) -> SeedData:
        """Seed k starts from ``erds[k]`` (its own warm-up), or every seed from one given ERD
        (offline-to-online) when ``erds`` has one entry; all of equal size."""
        first = erds[0]
        if len({e.size for e in erds}) != 1:
            raise ValueError("the seeds' starting ERDs must have the same size")
        data = cls(first.meta | {"collection": "online"}, seeds, max(capacity, first.size))
        for name, a in data.arrays.items():
            a[:, :first.size] = np.stack([e.arrays[name] for e in erds]) if len(erds) > 1 \
                else first.arrays[name]
        data.n = first.size
        return data

    @property
    def capacity(self) -> int:
        return self.arrays["reward"].shape[1]

    def put(self, k: int, row: dict) -> None:
        """Seed k's next transition, written in place at n (``grow`` makes it count once
        every seed has one)."""
        if self.n >= self.capacity:
            raise ValueError("SeedData is full")
        for name, v in row.items():
            self.arrays[name][k, self.n] = v

    def grow(self) -> None:
        self.n += 1

    def erd(self, k: int) -> ERD:
        """Seed k's data as an ERD (its own seed in the metadata)."""
        arrays = {name: a[k, :self.n].copy() for name, a in self.arrays.items()}
        episodes = int(arrays["episode"].max()) + 1 if self.n else 0
        return finish(arrays, self.meta | {"seed": self.seeds[k], "size": self.n}, episodes)

    def batch(self, idx: np.ndarray, obs_type: str, mean: np.ndarray, std: np.ndarray) -> Batch:
        """The transitions at ``idx`` (K, B), row k from seed k's data; actions scaled with the
        frozen (mean, std)."""
        ks, a = np.arange(idx.shape[0])[:, None], self.arrays
        return Batch(as_f32(a[f"obs_{obs_type}"][ks, idx]), as_f32((a["action"][ks, idx] - mean) / std),
                     as_f32(a["reward"][ks, idx]), as_f32(a[f"next_obs_{obs_type}"][ks, idx]),
                     as_f32(a["terminated"][ks, idx]))

    def state(self) -> dict:
        """As tensors (checkpoints load with torch's weights-only reader)."""
        return {"n": self.n, "arrays": {k: torch.from_numpy(v[:, :self.n].copy())
                                        for k, v in self.arrays.items()}}

    def load_state(self, state: dict) -> None:
        self.n = int(state["n"])
        for name, a in self.arrays.items():
            a[:, :self.n] = state["arrays"][name].numpy()


def exploration_noise(task, theta: float, std_fraction: float, rng: np.random.Generator) -> OUNoise:
    """OU noise around 0 in the actuator's units, stationary std ``std_fraction`` of the half
    range (per dimension), added to the actor's command."""
    return for_range(task.action_low, task.action_high, theta, std_fraction, rng,
                     task.action_dim, mu=0.0)


class Collector:
    """K tasks stepped with the actor's actions plus exploration noise, appending to ``data``."""

    def __init__(self, tasks: list, builders: list[dict], seeds: Sequence[int], data: SeedData,
                 theta: float, std_fraction: float):
        self.tasks, self.builders, self.seeds, self.data = tasks, builders, list(seeds), data
        self.task_rng = [numpy_rng(s, "online-task") for s in self.seeds]
        self.noise_rng = [{t: numpy_rng(s, f"online-noise/{t}") for t in OBS_TYPES}
                          for s in self.seeds]
        self.ou = [exploration_noise(t, theta, std_fraction, numpy_rng(s, "online-ou"))
                   for t, s in zip(tasks, self.seeds)]
        k = len(self.seeds)
        self.obs: list[dict] = [{} for _ in range(k)]
        self.state_now: list[np.ndarray] = [np.zeros(0)] * k
        self.start = [0] * k            # where seed k's current episode starts in its data
        self.step_in_episode = [0] * k
        self.episode = [int(data.arrays["episode"][i, :data.n].max()) + 1 if data.n else 0
                        for i in range(k)]
        self.at_start: list[dict] = [{} for _ in range(k)]
        for i in range(k):
            self._reset(i)

    def _streams(self, i: int) -> dict:
        return {"task": self.task_rng[i].bit_generator.state,
                "noise": {t: g.bit_generator.state for t, g in self.noise_rng[i].items()}}

    def _reset(self, i: int, save: bool = True) -> None:
        if save:
            self.at_start[i] = self._streams(i)
            self.start[i], self.step_in_episode[i] = self.data.n, 0
        task = self.tasks[i]
        task.reset(self.task_rng[i])
        parts = task.parts()
        self.obs[i] = {t: self.builders[i][t].reset(parts, self.noise_rng[i][t]) for t in OBS_TYPES}
        self.state_now[i] = task.state()
        self.ou[i].reset()

    def current(self, obs_type: str) -> np.ndarray:
        """(K, n) the observation each seed's actor acts on now."""
        return np.stack([o[obs_type] for o in self.obs]).astype(np.float32)

    def _advance(self, i: int, u: np.ndarray) -> tuple[dict, float, bool, bool]:
        task = self.tasks[i]
        reward, terminated, truncated = task.step(u)
        parts = task.parts()
        nxt = {t: self.builders[i][t].step(parts, u) for t in OBS_TYPES}
        self.step_in_episode[i] += 1
        return nxt, reward, terminated, truncated

    def step(self, a_scaled: np.ndarray, mean: np.ndarray, std: np.ndarray) -> None:
        """Act (u = clip(mean + std a + noise)) in every seed's env and append the transitions."""
        ended = []
        for i, task in enumerate(self.tasks):
            u = np.clip(mean + std * a_scaled[i] + self.ou[i].sample(), task.action_low,
                        task.action_high)
            prev_obs, prev_state, t = self.obs[i], self.state_now[i], self.step_in_episode[i]
            nxt, reward, terminated, truncated = self._advance(i, u)
            self.obs[i], self.state_now[i] = nxt, task.state()
            self.data.put(i, {**{f"obs_{ty}": prev_obs[ty] for ty in OBS_TYPES},
                              **{f"next_obs_{ty}": nxt[ty] for ty in OBS_TYPES},
                              "action": u, "reward": reward, "state": prev_state,
                              "next_state": self.state_now[i], "episode": self.episode[i],
                              "step": t, "terminated": terminated, "truncated": truncated})
            if terminated or truncated:
                ended.append(i)
        self.data.grow()
        for i in ended:
            self.episode[i] += 1
            self._reset(i)

    def state(self) -> dict:
        return {"at_start": self.at_start, "start": self.start, "episode": self.episode,
                "ou": [(torch.from_numpy(o.x.copy()), o.rng.bit_generator.state) for o in self.ou]}

    def load_state(self, state: dict) -> None:
        """Rebuild every env: the streams as at its episode's start, then replay the episode's
        stored actions; the exploration noise as it was at the checkpoint."""
        self.start, self.episode = list(state["start"]), list(state["episode"])
        for i in range(len(self.tasks)):
            streams = state["at_start"][i]
            self.task_rng[i].bit_generator.state = streams["task"]
            for t, g in self.noise_rng[i].items():
                g.bit_generator.state = streams["noise"][t]
            self.at_start[i] = streams
            self._reset(i, save=False)
            self.step_in_episode[i] = 0
            for j in range(self.start[i], self.data.n):
                self.obs[i], _, _, _ = self._advance(i, self.data.arrays["action"][i, j])
            self.state_now[i] = self.tasks[i].state()
            x, rng_state = state["ou"][i]
            self.ou[i].x[:] = x.numpy()
            self.ou[i].rng.bit_generator.state = rng_state
