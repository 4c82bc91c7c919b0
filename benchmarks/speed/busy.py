"""``busy``: the compiled learning step at K = 10 (child ``_learn``) with one core taken by a
spinning process, for each thread choice."""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
from dataclasses import replace

from benchmarks.speed.harness import every_core, listed, run_child
from mlddpg.config.params import Params

SPIN = "import time\nwhile True:\n    time.perf_counter()\n"  # one core's worth of someone else's job

# (name, threads, environment): two threads (the rule's choice at K = 10 before the busy-machine
# figure made one the default), the same with OpenMP's passive wait policy (idle threads sleep
# instead of spinning), and one thread
BUSY_CASES = (("2 threads", 2, {}),
              ("2 threads, OMP_WAIT_POLICY=PASSIVE", 2, {"OMP_WAIT_POLICY": "PASSIVE"}),
              ("1 thread", 1, {}))


def rate(threads: int, env: dict, busy: bool) -> float:
    """The compiled learning step at K = 10, with or without a second process spinning on the
    machine (not pinned: the scheduler places it, as it would another user's job)."""
    spin = subprocess.Popen([sys.executable, "-c", SPIN], preexec_fn=every_core) if busy else None
    try:
        return run_child("_learn", "10", "1", str(threads), env=env)
    finally:
        if spin is not None:
            spin.kill()
            spin.wait()


def section(rounds: int = 2) -> None:
    """Threads on a busy machine (one core taken by a spinning process): K = 10 compiled, every
    case quiet and busy, ``rounds`` interleaved rounds, medians. The engine rule's default may
    cost at most 1.5x against one thread there."""
    from mlddpg.learn import engine

    seen: dict = {(name, busy): [] for name, _, _ in BUSY_CASES for busy in (False, True)}
    for _ in range(rounds):
        for name, threads, env in BUSY_CASES:
            for busy in (False, True):
                seen[(name, busy)].append(rate(threads, env, busy))
    med = {key: statistics.median(v) for key, v in seen.items()}
    print(f"== learning updates on a busy machine (K = 10, compiled; {os.cpu_count()} cores, one "
          "taken by a spinning process) ==")
    one_busy = med[("1 thread", True)]
    for name, _, _ in BUSY_CASES:
        q, b = med[(name, False)], med[(name, True)]
        print(f"{name:36s}: quiet {q:7,.0f}  busy {b:7,.0f} seed-updates/s  (busy rounds: "
              f"{listed(seen[(name, True)])}); busy vs 1 thread busy: {b / one_busy:.2f}x")
    two = one_busy / med[("2 threads", True)]
    print(f"two threads when busy: {two:.2f}x slower than one; the 1.5x limit "
          f"{'holds' if two <= 1.5 else 'fails'} for them, so they are "
          f"{'fit' if two <= 1.5 else 'unfit'} for the default")
    threads = engine.choose(replace(Params().train, steps=10_000), 10).threads
    rule = next(name for name, n, env in BUSY_CASES if n == threads and not env)
    loss = one_busy / med[(rule, True)]
    print(f"the rule's default at K = 10: {rule}; target: it loses at most 1.5x against 1 thread "
          f"when busy: {'met' if loss <= 1.5 else 'NOT met'} ({loss:.2f}x)")
