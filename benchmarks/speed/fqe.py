"""``fqe``: mlddpg's batched FQE (child ``_fqe``) beside d3rlpy 2.8.1's FQE (``d3rlpy_fqe.py``
in .venv-d3rlpy)."""

from __future__ import annotations

import statistics
import time

from benchmarks.speed.harness import HERE, ROOT, last_number, listed, run_child
from mlddpg.config.params import FQEConfig, Params
from mlddpg.data import collect


def child(policies: int, seeds: int, compiled: bool, threads: int = 1) -> None:
    """Member-updates/s of mlddpg's FQE step: ``policies`` x ``seeds`` members in one batch,
    on the arm's 30K o_unrelated transitions, Q hidden 100, batch 64, on ``threads`` threads;
    the one-time table of next actions (``fqe.next_action_table``) counted, spread over the
    default 20,000 steps."""
    import torch

    from mlddpg.common.threads import setup_threads
    from mlddpg.data.replay import Transitions
    from mlddpg.evaluate import fqe
    from mlddpg.learn import engine
    from mlddpg.learn.nets import Actor

    setup_threads(threads)
    tr = Transitions.from_erd(collect.collect(Params(), "arm2", 30_000, seed=0), "unrelated")
    actors = [Actor(seeds, 18, 2, 100, [torch.Generator().manual_seed(1000 * i + k) for k in range(seeds)],
                    True, 0.01) for i in range(policies)]
    policy = fqe.stack_actors(actors)
    members = fqe.members_of(policies, range(seeds))
    cfg = FQEConfig()  # the defaults: Q hidden 100, batch 64
    st = fqe.start_state(18, 2, members, cfg, tr.obs)
    step = engine.wrap(engine.Engine(compiled, threads), fqe, "fqe_step")
    t = time.perf_counter()
    table = fqe.next_action_table(policy, tr.next_obs, len(members))
    once = time.perf_counter() - t  # pi(o') of every row: once per fit, spread over cfg.steps

    fqe.regress(st, step, policy, table, tr, cfg, 0.99, range(1, 21))  # warm up (and compile)
    rates = []
    for r in range(3):
        t = time.perf_counter()
        fqe.regress(st, step, policy, table, tr, cfg, 0.99, range(21 + 100 * r, 121 + 100 * r))
        rates.append(len(members) * 100 / (time.perf_counter() - t + once * 100 / cfg.steps))
    print(statistics.median(rates))


def section(rounds: int = 3) -> None:
    """FQE at 20 policies x 5 seeds as one batch (compiled) beside d3rlpy 2.8.1's FQE, which
    fits one policy at a time (benchmarks/speed/d3rlpy_fqe.py in its own venv), on 1 and on 2 threads
    each (the same count on both sides), interleaved rounds, medians."""
    py, erd = ROOT / ".venv-d3rlpy" / "bin" / "python", ROOT / "data" / "erd" / "arm2-s0.npz"
    ours, theirs = {1: [], 2: []}, {1: [], 2: []}
    for _ in range(rounds):
        for threads in (1, 2):
            if py.exists() and erd.exists():
                theirs[threads].append(last_number([str(py), str(HERE / "d3rlpy_fqe.py"), str(erd),
                                                    "300", "3", str(threads)]))
            ours[threads].append(run_child("_fqe", "20", "5", "1", str(threads)))
    print("== fitted Q evaluation (arm 30K o_unrelated, Q hidden [100, 100], batch 64) ==")
    for threads in (1, 2):
        rate = statistics.median(ours[threads])
        print(f"mlddpg FQE compiled, 20 policies x 5 seeds, {threads} thread(s): {rate:8,.0f} "
              f"policy-updates/s (rounds: {listed(ours[threads])})")
        if not theirs[threads]:
            print("(d3rlpy not run: `make bench-d3rlpy-env` and `make repro` (its ERD) first)")
            continue
        ref = statistics.median(theirs[threads])
        print(f"d3rlpy 2.8.1 FQE, one policy, {threads} thread(s)          : {ref:8,.0f} updates/s "
              f"(rounds: {listed(theirs[threads])})")
        print(f"at {threads} thread(s) each: {rate / ref:.1f}x d3rlpy")
    if theirs[1]:
        best = max((statistics.median(v), t) for t, v in ours.items())
        ref = max((statistics.median(v), t) for t, v in theirs.items())
        print(f"target >= 10x d3rlpy, each at its faster thread count (ours {best[1]}, d3rlpy's "
              f"{ref[1]}): {'met' if best[0] >= 10 * ref[0] else 'NOT met'} ({best[0] / ref[0]:.1f}x)")
