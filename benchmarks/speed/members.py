"""``members``: a batch of members with their own values (and prefixes) against K seeds of one
configuration: DDPG's compiled learning step with its mini-batches drawn, on one thread, each
case in a fresh process (child ``_members``), interleaved rounds, medians."""

from __future__ import annotations

import statistics
import time
from dataclasses import replace

from benchmarks.speed.harness import listed, run_child
from mlddpg.config.params import Params

CASES = ("seeds", "values", "prefixes")   # K seeds alike; K distinct values; and 3 prefixes
SIZES = (10_000, 20_000, 30_000)


def _erd():
    """The arm's 30K ERD of seed 0, collected once per machine into the temp folder."""
    import tempfile
    from pathlib import Path

    from mlddpg.data import collect, erd

    path = Path(tempfile.gettempdir()) / "mlddpg-bench-arm2-30000-s0.npz"
    if not path.is_file():
        erd.save(collect.collect(Params(), "arm2", 30_000, seed=0), path)
    return erd.load(path)


def _source(case: str, k: int):
    from mlddpg.data.replay import MemberPrefixes, Transitions

    erd = _erd()
    if case == "prefixes":
        return MemberPrefixes.from_erd(erd, "redundant", [SIZES[i % 3] for i in range(k)])
    return Transitions.from_erd(erd, "redundant")


def _values(case: str, k: int, cfg):
    """Distinct actor and critic rates, tau and lambda_c per member (``values``, ``prefixes``)."""
    from mlddpg.config.learners import TD3BCConfig, TD3Config
    from mlddpg.learn.member_values import member_values, uniform

    if case == "seeds":
        return uniform(k, cfg)
    f = [1 + i / k for i in range(k)]
    return member_values([(replace(cfg, actor_lr=cfg.actor_lr * f[i], critic_lr=cfg.critic_lr * f[i],
                                   tau=cfg.tau * f[i], critic_l2=cfg.critic_l2 * f[i]),
                           TD3Config(), TD3BCConfig()) for i in range(k)])


def child(k: int, case: str) -> None:
    """``_members K CASE``: prints the seed-updates/s, sampling included."""
    from mlddpg.common.threads import setup_threads
    from mlddpg.learn import ddpg, engine

    setup_threads(1)
    p = Params()
    tr = _source(case, k)
    lr = ddpg.make_learner(24, 2, tuple(range(k)), p.network, p.train, None, tr.obs,
                           _values(case, k, p.train))
    step = engine.step_function(engine.Engine(True, 1))

    def run(n: int) -> None:
        for _ in range(n):
            step(lr, tr.sample(lr.gens, p.train.batch_size), p.train)

    run(50)  # compile
    rates, steps = [], max(80, 8000 // k)
    for _ in range(7):
        t = time.perf_counter()
        run(steps)
        rates.append(k * steps / (time.perf_counter() - t))
    print(statistics.median(rates))


def section(rounds: int = 5, ks: tuple[int, ...] = (10, 30)) -> None:
    """K = 10 and 30: seeds of one configuration, members with distinct values, and members with
    distinct values on three ERD prefixes; ``rounds`` interleaved rounds of every case."""
    seen: dict = {}
    _erd()
    for _ in range(rounds):
        for k in ks:
            for case in CASES:
                seen.setdefault((k, case), []).append(run_child("_members", str(k), case))
    print("== members: DDPG's compiled step with its sampling, one thread (obs 24, act 2, batch 64) ==")
    for (k, case), rates in seen.items():
        r, base = statistics.median(rates), statistics.median(seen[(k, "seeds")])
        print(f"K = {k:2d} {case:8s}: {r:8,.0f} seed-updates/s  {r / base:5.3f}x the seeds' "
              f"(rounds: {listed(rates)})")


def _trained(tr, values, k: int, compiled: bool, steps: int = 200):
    from mlddpg.learn import ddpg, engine

    p = Params()
    lr = ddpg.make_learner(24, 2, tuple(range(k)), p.network, p.train, None, tr.obs, values)
    step = engine.step_function(engine.Engine(compiled, 1))
    for _ in range(steps):
        step(lr, tr.sample(lr.gens, p.train.batch_size), p.train)
    return lr


def _gap(a, b, i: int = 0) -> float:
    """The largest difference of member i's weights in two learners, relative to the largest
    weight of its tensor."""
    return max(float((x[i] - y[i]).abs().max() / y[i].abs().max().clamp_min(1e-30))
               for ma, mb in zip(a.modules().values(), b.modules().values())
               for x, y in zip(ma.state_dict().values(), mb.state_dict().values()) if x.dim() > 0)


def agreement() -> None:
    """Seed 0 after 200 learning steps, eager and compiled, in three pairs of batches: K = 1
    against K = 3 seeds alike; 3 seeds alike (numbers) against 3 members with their own values
    (seed 0 default, (K,) tensors); 3 such members against 7."""
    from mlddpg.common.threads import setup_threads
    from mlddpg.learn.member_values import uniform

    setup_threads(1)
    p, tr = Params(), _source("seeds", 1)
    print("== members' independence: seed 0's weights after 200 steps, largest relative gap ==")
    for compiled in (False, True):
        seeds3 = _trained(tr, uniform(3, p.train), 3, compiled)
        own3, own7 = (_trained(tr, _values("values", k, p.train), k, compiled) for k in (3, 7))
        pairs = {"K = 1 vs K = 3, seeds alike": (_trained(tr, uniform(1, p.train), 1, compiled), seeds3),
                 "3 alike (numbers) vs 3 members (tensors)": (seeds3, own3),
                 "3 members vs 7 members (tensors)": (own3, own7)}
        for name, (a, b) in pairs.items():
            print(f"{'compiled' if compiled else 'eager   '} {name:42s}: {_gap(a, b):.2e}")
