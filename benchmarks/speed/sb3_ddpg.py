"""Stable-Baselines3 DDPG rates (run in .venv-sb3, which has mlddpg installed).

    sb3_ddpg.py UPDATES REPEATS           # train(): gradient updates per second
    sb3_ddpg.py td3 UPDATES REPEATS       # the same for SB3's TD3 (policy delay 2, target noise 0.2)
    sb3_ddpg.py online STEPS REPEATS      # learn(): environment steps + updates per second

train(): obs 24, action 2, hidden [100, 100], batch 64, a 30,000-transition buffer of random
data, one thread. learn(): our registered ``mlddpg/TwoLinkArm-v0`` (o_unrelated, 18 inputs)
with train_freq 1 and gradient_steps 1 (one environment step and one update per step), the
same networks and batch, Gaussian action noise, after 1,000 steps of warm-up. Each prints one
number: the median of its repeats.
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
from stable_baselines3 import DDPG, TD3  # noqa: E402
from stable_baselines3.common.logger import configure  # noqa: E402


class Box24(gym.Env):
    observation_space = gym.spaces.Box(-np.inf, np.inf, (24,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)

    def reset(self, *, seed=None, options=None):
        return np.zeros(24, np.float32), {}

    def step(self, action):
        return np.zeros(24, np.float32), 0.0, False, False, {}


def main(updates: int = 1000, repeats: int = 3, algo=DDPG) -> None:
    torch.set_num_threads(1)
    torch.set_flush_denormal(True)
    model = algo("MlpPolicy", Box24(), batch_size=64, buffer_size=30_000, learning_starts=0,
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


def online(steps: int = 2000, repeats: int = 3) -> None:
    from stable_baselines3.common.noise import NormalActionNoise

    import mlddpg.envs.make  # noqa: F401  (registers mlddpg/TwoLinkArm-v0)

    torch.set_num_threads(1)
    torch.set_flush_denormal(True)
    env = gym.make("mlddpg/TwoLinkArm-v0", obs_type="unrelated")
    noise = NormalActionNoise(np.zeros(2), 0.2 * np.ones(2))
    model = DDPG("MlpPolicy", env, batch_size=64, buffer_size=200_000, learning_starts=1000,
                 train_freq=1, gradient_steps=1, action_noise=noise,
                 policy_kwargs={"net_arch": [100, 100]}, device="cpu", seed=0)
    model.set_logger(configure(None, []))
    model.learn(total_timesteps=1000 + 100)  # warm-up steps, then the first updates
    rates = []
    for _ in range(repeats):
        t = time.perf_counter()
        model.learn(total_timesteps=steps, reset_num_timesteps=False)
        rates.append(steps / (time.perf_counter() - t))
    print(f"{statistics.median(rates):.1f}")


if __name__ == "__main__":
    if sys.argv[1:2] == ["online"]:
        online(*(int(a) for a in sys.argv[2:]))
    elif sys.argv[1:2] == ["td3"]:
        main(*(int(a) for a in sys.argv[2:]), algo=TD3)
    else:
        main(*(int(a) for a in sys.argv[1:]))
