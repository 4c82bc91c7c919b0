"""``scaling``: the scaling table of docs/speed.md, one fresh process (child ``_scale``) per
cell: DDPG's compiled step over K, ERD sizes and observation widths."""

from __future__ import annotations

import os
import statistics
import subprocess
import time

import numpy as np

from benchmarks.speed.harness import ROOT, every_core, last_line, speed_cmd
from mlddpg.config.params import Params
from mlddpg.data import collect


def _rss() -> int:
    """Resident bytes of this process (Linux /proc/self/statm)."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def _tiled_erd(n: int):
    """The arm's 30K ERD of `make repro` (collected here when missing) tiled to ``n`` rows: a
    loaded ERD file's arrays and layout at any size (the rates do not depend on the values)."""
    from mlddpg.data import erd as erd_mod

    path = ROOT / "data" / "erd" / "arm2-s0.npz"
    base = erd_mod.load(path) if path.is_file() else collect.collect(Params(), "arm2", 30_000, seed=0)
    reps = -(-n // base.size)
    arrays = {k: np.concatenate([v] * reps)[:n] for k, v in base.arrays.items()}
    return erd_mod.ERD(arrays, base.meta)


def _synthetic(n: int, width: int):
    """``n`` transitions of observation width ``width`` and 2 actions, N(0, 1) draws."""
    import torch

    from mlddpg.data.replay import Transitions

    g = torch.Generator().manual_seed(0)
    r = lambda *shape: torch.randn(*shape, generator=g)  # noqa: E731
    return Transitions(r(n, width), r(n, 2), r(n), r(n, width), torch.zeros(n), np.zeros(2), np.ones(2))


def child(k: int, n: int, width: int, steps: int) -> None:
    """One cell of the scaling table in a fresh process: K seeds' compiled DDPG step (one
    thread), its compile time, and the seed-updates/s over ``steps`` steps on ``n`` transitions
    of width ``width`` (0: the arm's ERD layout tiled to n rows, o_redundant, 24 wide). The
    step is compiled on a small data set first; then the resident-memory growth from loading the
    data and learning from it is measured against the data's own bytes. Prints
    "rate compile_s growth_bytes data_bytes"."""
    from mlddpg.common.threads import setup_threads
    from mlddpg.data.replay import Transitions
    from mlddpg.learn import ddpg, engine

    setup_threads(1)
    params = Params()
    cfg = params.train
    lr = ddpg.make_learner(width or 24, 2, tuple(range(k)), params.network, cfg)
    step = engine.step_function(engine.Engine(True, 1))
    small = _synthetic(1000, width or 24)
    t = time.perf_counter()
    step(lr, small.batch(small.indices(lr.gens, cfg.batch_size)), cfg)
    compile_s = time.perf_counter() - t
    for _ in range(20):
        step(lr, small.batch(small.indices(lr.gens, cfg.batch_size)), cfg)
    del small
    before = _rss()
    if width:
        tr = _synthetic(n, width)
        data_bytes = sum(x.numel() * x.element_size() for x in (tr.obs, tr.action, tr.reward,
                                                                tr.next_obs, tr.terminal))
    else:
        erd = _tiled_erd(n)
        before, data_bytes = _rss(), sum(v.nbytes for v in erd.arrays.values())
        before -= data_bytes  # the tiled arrays stand for the file's, loaded
        tr = Transitions.from_erd(erd, "redundant")
    rates = []
    for _ in range(5):
        t = time.perf_counter()
        for _ in range(steps):
            step(lr, tr.batch(tr.indices(lr.gens, cfg.batch_size)), cfg)
        rates.append(k * steps / (time.perf_counter() - t))
    print(statistics.median(rates), compile_s, _rss() - before, data_bytes)


def _scale(k: int, n: int = 30_000, width: int = 24, steps: int | None = None) -> list[float]:
    steps = steps or max(40, 2000 // k)
    out = last_line(speed_cmd("_scale", str(k), str(n), str(width), str(steps)))
    return [float(v) for v in out.split()]


def _processes(k: int) -> float:
    """K single-seed processes at once (one thread each), their rates summed."""
    cmd = speed_cmd("_scale", "1", "30000", "24", "2000")
    procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True, cwd=ROOT, preexec_fn=every_core)
             for _ in range(k)]
    return sum(float(p.communicate()[0].strip().splitlines()[-1].split()[0]) for p in procs)


SCALE_K = (1, 2, 4, 10, 30, 64)
SCALE_N = (15_000, 90_000, 1_000_000)
SCALE_WIDTH = (18, 24, 192, 308)


def section() -> None:
    """The scaling table of docs/speed.md: DDPG's compiled step (one thread, batch 64, the arm's
    networks) at K seeds in one process, beside K single-seed runs one after another and K
    single-seed processes at once; over ERD sizes (rate, resident-memory growth against the
    data's bytes) and observation widths (K = 10). One fresh process per cell."""
    print(f"== scaling (DDPG compiled, 1 thread per process, batch 64, {os.cpu_count()} cores) ==")
    print("| K | seed-updates/s | per seed | compile s | K one after another | K processes at once |")
    print("| --- | --- | --- | --- | --- | --- |")
    one = None
    for k in SCALE_K:
        rate, comp, _, _ = _scale(k)
        one = rate if k == 1 else one
        procs = f"{_processes(k):,.0f}" if k <= 4 else "-"
        print(f"| {k} | {rate:,.0f} | {rate / k:,.0f} | {comp:.1f} | {one:,.0f} | {procs} |")
    print("\n| ERD transitions (K = 10) | seed-updates/s | data MB | resident growth MB | growth / data |")
    print("| --- | --- | --- | --- | --- |")
    for n in SCALE_N:
        rate, _, growth, data = _scale(10, n, 0)
        print(f"| {n:,} | {rate:,.0f} | {data / 1e6:.1f} | {growth / 1e6:.1f} | {growth / data:.2f} |")
    print("\n| observation width (K = 10, 30K) | seed-updates/s |")
    print("| --- | --- |")
    for w in SCALE_WIDTH:
        print(f"| {w} | {_scale(10, 30_000, w)[0]:,.0f} |")
