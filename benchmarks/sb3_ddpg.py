"""Stable-Baselines3 DDPG ``train()`` rate on a same-sized problem (run in benchmarks/.venv-sb3).

obs 24, action 2, hidden [100, 100], batch 64, a 30,000-transition buffer of random data,
one thread. Prints one number: gradient updates per second (median of the repeats).
"""

import os
import statistics
import sys
import tempfile
import time

os.environ.setdefault("SB3_LOGDIR", tempfile.mkdtemp())

import gymnasium as gym  # noqa: E402
import numpy as np  # noqa: E402
import torch  # noqa: E402
from stable_baselines3 import DDPG  # noqa: E402
from stable_baselines3.common.logger import configure  # noqa: E402


class Box24(gym.Env):
    observation_space = gym.spaces.Box(-np.inf, np.inf, (24,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)

    def reset(self, *, seed=None, options=None):
        return np.zeros(24, np.float32), {}

    def step(self, action):
        return np.zeros(24, np.float32), 0.0, False, False, {}


def main(updates: int = 1000, repeats: int = 3) -> None:
    torch.set_num_threads(1)
    torch.set_flush_denormal(True)
    model = DDPG("MlpPolicy", Box24(), batch_size=64, buffer_size=30_000, learning_starts=0,
                 policy_kwargs={"net_arch": [100, 100]}, device="cpu", seed=0)
    model.set_logger(configure(None, []))
    rng = np.random.default_rng(0)
    for _ in range(30_000):
        model.replay_buffer.add(rng.standard_normal((1, 24)), rng.standard_normal((1, 24)),
                                rng.uniform(-1, 1, (1, 2)), rng.standard_normal(1), np.zeros(1),
                                [{}])
    model.train(gradient_steps=100, batch_size=64)
    rates = []
    for _ in range(repeats):
        t = time.perf_counter()
        model.train(gradient_steps=updates, batch_size=64)
        rates.append(updates / (time.perf_counter() - t))
    print(f"{statistics.median(rates):.1f}")


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:]))
