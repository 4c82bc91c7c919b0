"""``online``: `mlddpg train --online` on the arm (child ``_online``) beside SB3 DDPG ``learn()``."""

from __future__ import annotations

import statistics
import time
from dataclasses import replace

from benchmarks.speed.harness import interleaved, listed, run_child, sb3
from mlddpg.config.params import Params


def child(k: int, algo: str) -> None:
    """Seed-steps/s of `mlddpg train --online` on the arm (o_unrelated): before each update
    every seed's environment takes one step with its actor's action plus the OU noise and the
    transition joins its data (ML-DDPG: and one model update, on the same engine); the source
    and the learner are built as the CLI builds them, after the CLI's 1,000-step warm-up, for a
    40,000-step run."""
    from mlddpg.build import online_run as online_build
    from mlddpg.common.threads import setup_threads
    from mlddpg.learn import ddpg, engine

    p = Params()
    d = replace(p.train_defaults, algo=algo, obs="unrelated", seeds=f"0-{k - 1}")
    c = replace(p.train, steps=40_000)
    b = online_build.online_run(p, d, c, "arm2", None, p, None, 1000, p.pretrain.objective)
    eng, source = engine.choose(c, k), b.source
    setup_threads(eng.threads)
    lr = ddpg.make_learner(source.obs.shape[-1], source.action_dim(), b.run.spec.seeds, p.network,
                           c, b.state_layer, source.obs)
    step_fn, at = engine.step_function(eng), 0
    source.set_engine(eng)  # as the trainer hands it over: ML-DDPG's model update on the engine

    def go(n: int) -> None:
        nonlocal at
        for _ in range(n):
            source.advance(lr, at)
            step_fn(lr, source.sample(lr.gens, c.batch_size), c)
            at += 1

    go(50)  # compile and warm up
    steps, rates = max(100, 2000 // k), []
    for _ in range(5):
        t = time.perf_counter()
        go(steps)
        rates.append(k * steps / (time.perf_counter() - t))
    print(statistics.median(rates))


def rate(k: int, algo: str) -> float:
    return run_child("_online", str(k), algo)


ONLINE_CASES = ((1, "ddpg"), (10, "ddpg"), (1, "mlddpg"), (10, "mlddpg"))


def section(rounds: int = 3) -> None:
    """Online learning on the arm: seed-steps/s (one environment step and one update per seed)
    at K = 1 and 10 with the engine rule's threads, beside SB3 DDPG ``learn()`` (train_freq 1,
    gradient_steps 1) on ``mlddpg/TwoLinkArm-v0``, one thread: interleaved rounds, medians."""
    ref_median, ref, seen = interleaved(ONLINE_CASES, rate, lambda: sb3("online", "2000", "3"), rounds)
    print("== online learning, arm o_unrelated (one env step + one update per seed) ==")
    if ref_median:
        print(f"SB3 DDPG learn(), 1 thread       : {ref_median:8,.0f} steps/s (rounds: {listed(ref)})")
    from mlddpg.learn import engine

    for (k, algo), rates in ((c, seen[c]) for c in ONLINE_CASES):
        r = statistics.median(rates)
        threads = engine.choose(replace(Params().train, steps=40_000), k).threads
        ratio = f"   {r / ref_median:5.2f}x SB3" if ref_median else ""
        print(f"mlddpg --online {algo:6s} K = {k:2d}, {threads} thread(s): {r:8,.0f} seed-steps/s"
              f"{ratio} (rounds: {listed(rates)})")
    if ref_median:
        ten = statistics.median(seen[(10, "ddpg")])
        print(f"target DDPG K = 10 >= 5x SB3: {'met' if ten >= 5 * ref_median else 'NOT met'} "
              f"({ten / ref_median:.2f}x)")
        ml = statistics.median(seen[(10, "mlddpg")])
        print(f"target ML-DDPG K = 10 >= 8x SB3: {'met' if ml >= 8 * ref_median else 'NOT met'} "
              f"({ml / ref_median:.2f}x)")
