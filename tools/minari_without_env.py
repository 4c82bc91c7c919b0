"""Write an ERD's episodes as a Minari dataset that names no env (no env spec, no eval env):
the situation of logs from a plant nobody can simulate. Observations are the ERD's internal
state s (each episode's states and its last next state), actions, rewards, terminations and
truncations as recorded. Usage: minari_without_env.py ERD DATASET_ID (MINARI_DATASETS_PATH
decides where it goes)."""

import sys
import warnings

import gymnasium as gym
import minari
import numpy as np
from minari.data_collector import EpisodeBuffer

from mlddpg.data import erd


def main(path: str, dataset_id: str) -> None:
    e = erd.load(path)
    a = e.arrays
    starts = np.flatnonzero(np.r_[True, a["episode"][1:] != a["episode"][:-1]])
    ends = np.r_[starts[1:], len(a["episode"])]
    eps = []
    for i, (s, t) in enumerate(zip(starts, ends)):
        obs = np.concatenate([a["state"][s:t], a["next_state"][t - 1:t]]).astype(np.float32)
        eps.append(EpisodeBuffer(id=i, observations=obs, actions=a["action"][s:t].astype(np.float32),
                                 rewards=a["reward"][s:t].tolist(),
                                 terminations=a["terminated"][s:t].astype(bool).tolist(),
                                 truncations=a["truncated"][s:t].astype(bool).tolist()))
    low, high = a["action"].min(0), a["action"].max(0)   # no env to ask: the data's own range
    with warnings.catch_warnings():  # Minari's advice on a dataset without env or eval env
        warnings.simplefilter("ignore", UserWarning)
        minari.create_dataset_from_buffers(
            dataset_id, eps, observation_space=gym.spaces.Box(-np.inf, np.inf, (e.meta["state_dim"],),
                                                             np.float32),
            action_space=gym.spaces.Box(low.astype(np.float32), high.astype(np.float32)),
            algorithm_name="OU exploration (mlddpg collect)", author="mlddpg", author_email="-",
            code_permalink="-", description=f"{e.meta['env']} ERD {path} without its env")
    print(f"wrote Minari dataset {dataset_id}: {len(eps)} episodes, {e.size} steps")


if __name__ == "__main__":
    main(*sys.argv[1:3])
