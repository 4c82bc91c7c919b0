"""``floor``: the learning step's matrix products alone (child ``_floor``) against the whole
compiled step (child ``_learn``), beside SB3's DDPG and TD3 ``train()``."""

from __future__ import annotations

import statistics
import time
from dataclasses import replace

import numpy as np

from benchmarks.speed import learn
from benchmarks.speed.harness import arm_transitions, print_sb3, run_child, with_sb3
from mlddpg.config.params import Params

MATMULS = ("aten::bmm", "aten::baddbmm", "aten::mm", "aten::addmm")


def _step_products(k: int, name: str) -> tuple[list[tuple[str, list[list[int]]]], int]:
    """The matrix products of one cycle of learner ``name``'s compiled learning step at K
    seeds (TD3's: ``policy_delay`` steps, one with the actor update), as the profiler records
    the graph's calls of them: (op, input shapes). (Compiled without the C++ wrapper, whose
    calls the profiler does not see; the graph is the same.)"""
    import torch._inductor.config as inductor
    from torch.profiler import ProfilerActivity, profile

    from mlddpg.build.offline_run import learner_settings
    from mlddpg.config.learners import learner
    from mlddpg.learn import engine

    params = Params()
    cfg = replace(params.train, learner=name)
    kind = learner(name).load()
    lr = kind.make(24, 2, tuple(range(k)), params.network, cfg)
    step = kind.stepper(engine.Engine(True, 1), learner_settings(params, name))
    inductor.cpp_wrapper = False
    tr = arm_transitions()
    cycle = 1 if name == "ddpg" else params.td3.policy_delay
    for n in range(1, 2 * cycle + 1):
        step(lr, tr.batch(tr.indices(lr.gens, cfg.batch_size)), cfg, n)
    batch = tr.batch(tr.indices(lr.gens, cfg.batch_size))
    with profile(activities=[ProfilerActivity.CPU], record_shapes=True) as prof:
        for n in range(1, cycle + 1):
            step(lr, batch, cfg, n)
    calls = [(e.name, [list(s) for s in e.input_shapes if s]) for e in prof.events() if e.name in MATMULS]
    return calls, cycle


def _flops(op: str, shapes: list[list[int]]) -> int:
    a, b = (shapes[1], shapes[2]) if op in ("aten::baddbmm", "aten::addmm") else (shapes[0], shapes[1])
    return 2 * int(np.prod(a)) * b[-1]


def _gemm_rate(threads: int) -> float:
    """FLOP/s of one large matrix product (1024 x 1024 x 1024, float32) on ``threads``
    threads, median of 5: what this CPU's matrix kernels reach at their best."""
    import torch

    a, b = torch.rand(1024, 1024), torch.rand(1024, 1024)
    torch.mm(a, b)
    times = []
    for _ in range(5):
        t = time.perf_counter()
        torch.mm(a, b)
        times.append(time.perf_counter() - t)
    return 2 * 1024**3 / statistics.median(times)


def child(k: int, threads: int, name: str, what: str = "products") -> None:
    """Seconds per learning step of the step's matrix products alone, run back to back on
    random operands of the recorded shapes (median of 7 repeats of 200 cycles); prints the
    GFLOP/s they reach and the seed-updates/s they allow. ``what`` "bound": the seed-updates/s
    the step's FLOPs allow at this CPU's large-product rate (``_gemm_rate``) instead."""
    import torch

    from mlddpg.common.threads import setup_threads

    setup_threads(threads)
    calls, cycle = _step_products(k, name)
    if what == "bound":
        flops = sum(_flops(op, s) for op, s in calls) / cycle / k
        peak = _gemm_rate(threads)
        print(f"{flops / 1e6:.2f} MFLOP per seed-update, large products at {peak / 1e9:.1f} GFLOP/s")
        print(peak / flops)
        return
    g = torch.Generator().manual_seed(0)
    ops = []
    for op, shapes in calls:
        n_in = 3 if op in ("aten::baddbmm", "aten::addmm") else 2
        t = [torch.rand(s, generator=g) for s in shapes]
        fn = {"aten::bmm": torch.bmm, "aten::baddbmm": torch.baddbmm, "aten::mm": torch.mm,
              "aten::addmm": torch.addmm}[op]
        ops.append((fn, t[:n_in], {"out": t[n_in]} if len(t) > n_in else {}))
    flops = sum(_flops(op, s) for op, s in calls) / cycle

    def run(n: int) -> None:
        for _ in range(n):
            for fn, t, out in ops:
                fn(*t, **out)

    run(20)
    times = []
    for _ in range(7):
        t0 = time.perf_counter()
        run(200)
        times.append((time.perf_counter() - t0) / (200 * cycle))
    sec = statistics.median(times)
    print(f"{len(calls) / cycle:.1f} products/step, {flops / k / 1e6:.2f} MFLOP per seed-update, "
          f"{flops / sec / 1e9:.1f} GFLOP/s")
    print(k / sec)


# (K, threads, learner) of the floor: the products alone, and the compiled step beside them
FLOOR_CASES = ((10, 1, "ddpg"), (10, 2, "ddpg"), (10, 1, "td3bc"), (10, 2, "td3bc"))


def _rate(k, threads, name, what):
    if what in ("products", "bound"):
        return run_child("_floor", str(k), str(threads), name, what)
    return learn.rate(k, True, threads, name)


def section(rounds: int = 3) -> None:
    """The learning step's floor on this machine: its matrix products alone (``child``)
    against the whole compiled step at the same K and threads, beside SB3's DDPG and TD3
    ``train()`` on one thread, ``rounds`` interleaved rounds, medians: how far a learning step
    at batch 64 can go here whatever else it saves."""
    cases = [(*c, w) for c in FLOOR_CASES for w in ("bound", "products", "step")]
    base, seen = with_sb3(cases, _rate, rounds)
    sb3, sb3_td3 = base["DDPG"][0], base["TD3"][0]
    print("== the learning step's floor: its matrix products alone (obs 24, act 2, hidden 100, batch 64) ==")
    print_sb3(base)
    for k, threads, name in FLOOR_CASES:
        bound = statistics.median(seen[(k, threads, name, "bound")])
        floor = statistics.median(seen[(k, threads, name, "products")])
        step = statistics.median(seen[(k, threads, name, "step")])
        base = sb3 if name == "ddpg" else sb3_td3
        vs = (f"; bound {bound / base:5.2f}x, floor {floor / base:5.2f}x, step {step / base:5.2f}x "
              f"SB3 {'DDPG' if name == 'ddpg' else 'TD3'}") if base else ""
        print(f"mlddpg {name:5s} K = {k}, {threads} thread(s): FLOP bound {bound:8,.0f}, products alone "
              f"{floor:8,.0f}, compiled step {step:8,.0f} seed-updates/s ({step / floor:.0%} of the "
              f"floor){vs}")
