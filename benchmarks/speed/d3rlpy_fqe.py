"""d3rlpy 2.8.1's fitted Q evaluation rate (run in .venv-d3rlpy: `make bench-d3rlpy-env`).

    d3rlpy_fqe.py ERD UPDATES REPEATS [THREADS]

One FQE (one policy: a d3rlpy DDPG built on the data, hidden [100, 100]) on the ERD's 30,000
o_unrelated transitions as d3rlpy's MDPDataset, Q hidden [100, 100], batch 64, THREADS torch
threads (default 1), on the CPU; ``FQE.update`` on a sampled mini-batch per step (its own
sampling and host syncs included, as its ``fit`` runs them). Prints the median of the repeats:
updates per second.
"""

import statistics
import sys
import time

import d3rlpy
import numpy as np
import torch


def _dataset(path: str, size: int = 30000):
    z = np.load(path, allow_pickle=False)
    obs = z["obs_unrelated"][:size].astype(np.float32)
    act = z["action"][:size].astype(np.float32)
    ep = z["episode"][:size]
    ends = np.r_[ep[1:] != ep[:-1], True]
    term = z["terminated"][:size].astype(np.float32)
    return d3rlpy.dataset.MDPDataset(obs, act, z["reward"][:size].astype(np.float32), term,
                                     (ends & (term == 0)).astype(np.float32))


def main(path: str, updates: int = 300, repeats: int = 3, threads: int = 1) -> None:
    torch.set_num_threads(threads)
    d3rlpy.seed(0)
    data = _dataset(path)
    enc = d3rlpy.models.VectorEncoderFactory
    policy = d3rlpy.algos.DDPGConfig(actor_encoder_factory=enc([100, 100]),
                                     critic_encoder_factory=enc([100, 100])).create(device="cpu:0")
    policy.build_with_dataset(data)
    fqe = d3rlpy.ope.FQE(algo=policy, config=d3rlpy.ope.FQEConfig(
        batch_size=64, encoder_factory=enc([100, 100]), target_update_interval=100), device="cpu:0")
    fqe.build_with_dataset(data)
    for _ in range(20):
        fqe.update(data.sample_transition_batch(64))
    rates = []
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(updates):
            fqe.update(data.sample_transition_batch(64))
        rates.append(updates / (time.perf_counter() - t))
    print(f"{statistics.median(rates):.1f}")


if __name__ == "__main__":
    main(sys.argv[1], *(int(a) for a in sys.argv[2:]))
