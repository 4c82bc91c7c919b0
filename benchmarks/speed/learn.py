"""``learn``: each learner's compiled learning step at K seeds (child ``_learn``, one
configuration per fresh process) beside SB3's DDPG and TD3 ``train()``."""

from __future__ import annotations

import statistics
import time
from dataclasses import replace

from benchmarks.speed.harness import arm_transitions, listed, print_sb3, run_child, with_sb3
from mlddpg.config.params import Params


def ours_rate(tr, k: int, threads: int, steps: int, repeats: int, compiled: bool,
              name: str = "ddpg") -> float:
    """Seed-updates/s of learner ``name``'s learning step through the engine, after compiling
    (TD3's steps alternate: an actor update every second one, as in training)."""
    from mlddpg.build.offline_run import learner_settings
    from mlddpg.common.threads import setup_threads
    from mlddpg.config.learners import learner
    from mlddpg.learn import engine

    setup_threads(threads)
    params = Params()
    cfg = replace(params.train, learner=name)
    kind = learner(name).load()
    lr = kind.make(24, 2, tuple(range(k)), params.network, cfg)
    step = kind.stepper(engine.Engine(compiled, threads), learner_settings(params, name))
    done = [0]

    def run(n: int) -> None:
        for _ in range(n):
            done[0] += 1
            step(lr, tr.batch(tr.indices(lr.gens, cfg.batch_size)), cfg, done[0])

    run(50)  # warm up (and compile)
    rates = []
    for _ in range(repeats):
        t = time.perf_counter()
        run(steps)
        rates.append(k * steps / (time.perf_counter() - t))
    return statistics.median(rates)


def rate(k: int, compiled: bool, threads: int, name: str = "ddpg") -> float:
    """The learning step of learner ``name`` at K seeds on ``threads`` threads (child ``_learn``)."""
    return run_child("_learn", str(k), str(int(compiled)), str(threads), name)


def child(k: int, compiled: bool, threads: int = 0, name: str = "ddpg") -> None:
    """``_learn K COMPILED [THREADS [LEARNER]]``: prints the seed-updates/s (threads 0: the
    engine rule's)."""
    from mlddpg.learn import engine

    threads = threads or engine.choose(Params().train, k).threads
    steps = max(40, 4000 // k)
    print(ours_rate(arm_transitions(), k, threads, steps, 7, compiled, name))


# (K, compiled, threads, learner): the rule's one thread, and two (opt-in) where they pay on a
# quiet machine; TD3 and TD3+BC at K = 10 beside SB3's TD3
LEARN_CASES = ((1, True, 1, "ddpg"), (10, True, 1, "ddpg"), (10, True, 2, "ddpg"),
               (30, True, 2, "ddpg"), (10, False, 2, "ddpg"), (10, True, 1, "td3"),
               (10, True, 1, "td3bc"))


def section(rounds: int = 3) -> None:
    """Seed-updates/s of each learner's one learning step (compiled; DDPG eager at K = 10 for
    reference) at the K and threads of ``LEARN_CASES``, beside SB3's DDPG and TD3 ``train()`` on
    one thread: ``rounds`` interleaved rounds of every case, medians."""
    base, seen = with_sb3(LEARN_CASES, rate, rounds)
    sb3, sb3_td3 = base["DDPG"][0], base["TD3"][0]
    print("== learning updates (obs 24, act 2, hidden 100, batch 64) ==")
    print_sb3(base, " " * 10)
    for (k, compiled, threads, name), rates in seen.items():
        r, base = statistics.median(rates), sb3 if name == "ddpg" else sb3_td3
        ratio = f"   {r / base:5.2f}x SB3 {'DDPG' if name == 'ddpg' else 'TD3'}" if base else ""
        how = "compiled" if compiled else "eager   "
        print(f"mlddpg {name:5s} {how} K = {k:2d}, {threads} thread(s): {r:8,.0f} seed-updates/s"
              f"{ratio} (rounds: {listed(rates)})")
    if sb3:
        ten = statistics.median(seen[(10, True, 2, "ddpg")])
        print(f"target K = 10 >= 10x SB3: {'met' if ten >= 10 * sb3 else 'NOT met'} ({ten / sb3:.2f}x)")
    if sb3_td3:
        for name in ("td3", "td3bc"):
            r = statistics.median(seen[(10, True, 1, name)])
            print(f"target {name} K = 10 >= 10x SB3 TD3: {'met' if r >= 10 * sb3_td3 else 'NOT met'} "
                  f"({r / sb3_td3:.2f}x)")
