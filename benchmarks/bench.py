"""mlddpg benchmarks: prints each figure beside what it is compared against.

    python -m benchmarks.speed            # everything
    python -m benchmarks.speed collect    # one section

Figures are medians of interleaved repeats measured in this one run, on one core.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from dataclasses import replace

import mujoco
import numpy as np

from mlddpg.config.params import FQEConfig, Params
from mlddpg.data import collect
from mlddpg.envs.arm2 import build_model


def _median_rate(fn, n_items: int, repeats: int) -> list[float]:
    rates = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        rates.append(n_items / (time.perf_counter() - t))
    return rates


def bench_collect(repeats: int = 5) -> None:
    """Arm ERD collection (both observation types, OU policy) vs raw MuJoCo control steps."""
    params = Params()
    cfg = params.arm2
    model = build_model(cfg)
    data = mujoco.MjData(model)
    n = 10_000

    def raw():
        for _ in range(n):
            mujoco.mj_step(model, data, nstep=cfg.substeps)

    def full():
        collect.collect(params, "arm2", n, seed=0)

    raw_rates, coll_rates = [], []
    for _ in range(repeats):  # interleaved, so both see the same machine load
        raw_rates += _median_rate(raw, n, 1)
        coll_rates += _median_rate(full, n, 1)
    r, c = statistics.median(raw_rates), statistics.median(coll_rates)
    print("== collect (arm2, one core) ==")
    print(f"raw MuJoCo mj_step x{cfg.substeps} : {r:10,.0f} control steps/s (median of {repeats})")
    print(f"mlddpg collect      : {c:10,.0f} transitions/s (median of {repeats}; both obs types,"
          f" OU, states, rewards)")
    print(f"ratio collect / raw : {c / r:10.2f}    target >= 10,000 transitions/s:"
          f" {'met' if c >= 10_000 else 'NOT met'}")


def _ours_rate(tr, k: int, threads: int, steps: int, repeats: int, compiled: bool,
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


def _arm_transitions():
    from mlddpg.data.replay import Transitions

    return Transitions.from_erd(collect.collect(Params(), "arm2", 30_000, seed=0), "redundant")  # 24, 2


def _child(*args: str, env: dict | None = None) -> float:
    """One configuration (``bench.py _learn|_online ...``) in a fresh process started on every
    core (OpenMP binds its threads to the mask it starts with); its last printed number."""
    return _last_number([sys.executable, __file__, *args], env)


def _every_core() -> None:
    """A child's start: every core (OpenMP binds its threads to the mask it starts with)."""
    os.sched_setaffinity(0, _ALL_CORES or range(os.cpu_count()))


def _last_line(cmd: list[str], env: dict | None = None) -> str:
    """Run ``cmd`` started on every core; the last line it prints."""
    import subprocess

    out = subprocess.run(cmd, capture_output=True, text=True, check=True,
                         env=None if env is None else os.environ | env, preexec_fn=_every_core)
    return out.stdout.strip().splitlines()[-1]


def _last_number(cmd: list[str], env: dict | None = None) -> float:
    """Run ``cmd`` started on every core; the last number it prints."""
    return float(_last_line(cmd, env))


def _child_rate(k: int, compiled: bool, threads: int, name: str = "ddpg") -> float:
    """The learning step of learner ``name`` at K seeds on ``threads`` threads."""
    return _child("_learn", str(k), str(int(compiled)), str(threads), name)


def _learn_child(k: int, compiled: bool, threads: int = 0, name: str = "ddpg") -> None:
    from mlddpg.learn import engine

    threads = threads or engine.choose(Params().train, k).threads
    steps = max(40, 4000 // k)
    print(_ours_rate(_arm_transitions(), k, threads, steps, 7, compiled, name))


def _sb3(*args: str) -> float | None:
    """``sb3_ddpg.py ARGS`` in .venv-sb3 (None, with a hint, where it cannot run)."""
    import subprocess
    from pathlib import Path

    here = Path(__file__).parent
    py = here / ".venv-sb3" / "bin" / "python"
    if not py.exists():
        print("(SB3 not installed: `make bench-sb3-env` creates .venv-sb3)")
        return None
    out = subprocess.run([str(py), str(here / "sb3_ddpg.py"), *args], capture_output=True, text=True)
    if out.returncode != 0:  # e.g. a venv made before it installed the project
        print(f"(SB3 failed: {(out.stderr.strip().splitlines() or ['?'])[-1]}; "
              "`.venv-sb3/bin/pip install -e .` installs mlddpg there)")
        return None
    return float(out.stdout.strip().splitlines()[-1])


def _interleaved(cases, rate, sb3, rounds: int) -> tuple[float | None, list[float], dict]:
    """``rounds`` rounds of SB3 and every case one after the other (all see the same machine
    load): SB3's median (None without SB3), its rounds, and each case's rounds."""
    seen: dict = {"sb3": []} | {c: [] for c in cases}
    for _ in range(rounds):
        v = sb3()
        if v is not None:
            seen["sb3"].append(v)
        for case in cases:
            seen[case].append(rate(*case))
    ref = seen.pop("sb3")
    return (statistics.median(ref) if ref else None), ref, seen


SB3_TD3 = ("sb3-td3",)  # the case of SB3's TD3 train() among a section's cases


def _with_sb3(cases, rate, rounds: int) -> tuple[dict, dict]:
    """``rounds`` interleaved rounds of SB3's DDPG, SB3's TD3 and every case (``rate(*case)``):
    SB3's {"DDPG": (median, rounds), "TD3": (median, rounds)} (median None without SB3) and
    each case's rounds."""
    every = (*cases, SB3_TD3)
    sb3, ref, seen = _interleaved(every, lambda *c: _sb3("td3", "1000", "3") if c == SB3_TD3
                                  else rate(*c), lambda: _sb3("1000", "3"), rounds)
    td3 = [v for v in seen.pop(SB3_TD3) if v is not None]
    return {"DDPG": (sb3, ref), "TD3": (statistics.median(td3) if td3 else None, td3)}, seen


def _print_sb3(sb3: dict, pad: str = "") -> None:
    for name, (v, rs) in sb3.items():
        if v:
            print(f"SB3 {name:4s} train(), 1 thread{pad} : {v:8,.0f} updates/s (rounds: {_rounds(rs)})")


def _rounds(rates: list[float]) -> str:
    return ", ".join(f"{v:,.0f}" for v in rates)


# (K, compiled, threads, learner): the rule's one thread, and two (opt-in) where they pay on a
# quiet machine; TD3 and TD3+BC at K = 10 beside SB3's TD3
LEARN_CASES = ((1, True, 1, "ddpg"), (10, True, 1, "ddpg"), (10, True, 2, "ddpg"),
               (30, True, 2, "ddpg"), (10, False, 2, "ddpg"), (10, True, 1, "td3"),
               (10, True, 1, "td3bc"))


def bench_learn(rounds: int = 3) -> None:
    """Seed-updates/s of each learner's one learning step (compiled; DDPG eager at K = 10 for
    reference) at the K and threads of ``LEARN_CASES``, beside SB3's DDPG and TD3 ``train()`` on
    one thread: ``rounds`` interleaved rounds of every case, medians."""
    base, seen = _with_sb3(LEARN_CASES, _child_rate, rounds)
    sb3, sb3_td3 = base["DDPG"][0], base["TD3"][0]
    print("== learning updates (obs 24, act 2, hidden 100, batch 64) ==")
    _print_sb3(base, " " * 10)
    for (k, compiled, threads, name), rates in seen.items():
        rate, base = statistics.median(rates), sb3 if name == "ddpg" else sb3_td3
        ratio = f"   {rate / base:5.2f}x SB3 {'DDPG' if name == 'ddpg' else 'TD3'}" if base else ""
        how = "compiled" if compiled else "eager   "
        print(f"mlddpg {name:5s} {how} K = {k:2d}, {threads} thread(s): {rate:8,.0f} seed-updates/s"
              f"{ratio} (rounds: {_rounds(rates)})")
    if sb3:
        ten = statistics.median(seen[(10, True, 2, "ddpg")])
        print(f"target K = 10 >= 10x SB3: {'met' if ten >= 10 * sb3 else 'NOT met'} ({ten / sb3:.2f}x)")
    if sb3_td3:
        for name in ("td3", "td3bc"):
            r = statistics.median(seen[(10, True, 1, name)])
            print(f"target {name} K = 10 >= 10x SB3 TD3: {'met' if r >= 10 * sb3_td3 else 'NOT met'} "
                  f"({r / sb3_td3:.2f}x)")


def _online_child(k: int, algo: str) -> None:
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


def _online_rate(k: int, algo: str) -> float:
    return _child("_online", str(k), algo)


ONLINE_CASES = ((1, "ddpg"), (10, "ddpg"), (1, "mlddpg"), (10, "mlddpg"))


def bench_online(rounds: int = 3) -> None:
    """Online learning on the arm: seed-steps/s (one environment step and one update per seed)
    at K = 1 and 10 with the engine rule's threads, beside SB3 DDPG ``learn()`` (train_freq 1,
    gradient_steps 1) on ``mlddpg/TwoLinkArm-v0``, one thread: interleaved rounds, medians."""
    sb3, ref, seen = _interleaved(ONLINE_CASES, _online_rate, lambda: _sb3("online", "2000", "3"),
                                  rounds)
    print("== online learning, arm o_unrelated (one env step + one update per seed) ==")
    if sb3:
        print(f"SB3 DDPG learn(), 1 thread       : {sb3:8,.0f} steps/s (rounds: {_rounds(ref)})")
    from mlddpg.learn import engine

    for (k, algo), rates in ((c, seen[c]) for c in ONLINE_CASES):
        rate = statistics.median(rates)
        threads = engine.choose(replace(Params().train, steps=40_000), k).threads
        ratio = f"   {rate / sb3:5.2f}x SB3" if sb3 else ""
        print(f"mlddpg --online {algo:6s} K = {k:2d}, {threads} thread(s): {rate:8,.0f} seed-steps/s"
              f"{ratio} (rounds: {_rounds(rates)})")
    if sb3:
        ten = statistics.median(seen[(10, "ddpg")])
        print(f"target DDPG K = 10 >= 5x SB3: {'met' if ten >= 5 * sb3 else 'NOT met'} ({ten / sb3:.2f}x)")
        ml = statistics.median(seen[(10, "mlddpg")])
        print(f"target ML-DDPG K = 10 >= 8x SB3: {'met' if ml >= 8 * sb3 else 'NOT met'} ({ml / sb3:.2f}x)")


def bench_octopus(repeats: int = 5) -> None:
    """Octopus ERD collection vs MuJoCo alone (RK4, 25 sub-steps, no extra forces), and the cost
    of one call of the compiled passive-force callback (pressure, drag, gravity)."""
    from mlddpg.envs import octopus

    params = Params()
    plant = octopus.OctopusPlant(params.octopus)
    m, d = plant.model, plant.data
    n_actions, n_calls = 500, 20_000
    u = np.full(36, 0.5)

    def raw():
        plant.reset()
        d.ctrl[:] = u
        for _ in range(n_actions):
            mujoco.mj_step(m, d, nstep=octopus.SUBSTEPS)

    def with_forces():
        plant.reset()
        for _ in range(n_actions):
            plant.step(u)

    def callback():
        for _ in range(n_calls):
            octopus._callback(m, d)

    def collection():
        collect.collect(params, "octopus", n_actions, seed=0)

    callback()  # compile / load the numba cache outside the timing
    rates = {k: [] for k in ("raw", "forces", "callback", "collect")}
    for _ in range(repeats):
        rates["raw"] += _median_rate(raw, n_actions, 1)
        rates["forces"] += _median_rate(with_forces, n_actions, 1)
        rates["callback"] += _median_rate(callback, n_calls, 1)
        rates["collect"] += _median_rate(collection, n_actions, 1)
    med = {k: statistics.median(v) for k, v in rates.items()}
    print("== octopus (one core) ==")
    print(f"MuJoCo alone, RK4 x{octopus.SUBSTEPS}   : {med['raw']:10,.0f} actions/s (median of {repeats})")
    print(f"plus pressure/drag/gravity : {med['forces']:10,.0f} actions/s "
          f"({med['forces'] / med['raw']:.2f} of MuJoCo alone; 100 callbacks per action)")
    print(f"one passive callback       : {1e6 / med['callback']:10.2f} us")
    print(f"mlddpg collect --env octopus: {med['collect']:9,.0f} transitions/s (both obs types, OU, "
          f"touch test)    target >= 500: {'met' if med['collect'] >= 500 else 'NOT met'}")


def bench_evaluate(repeats: int = 7) -> None:
    """One learning-curve evaluation of the arm (5 seeds, 1,000 greedy steps each, o_unrelated):
    vectorised (TwoLinkArmBatch) vs seed by seed (SeedBatch), and MuJoCo alone for the floor."""
    import torch

    from mlddpg.common.seeding import torch_generator
    from mlddpg.envs.batch import SeedBatch
    from mlddpg.envs.make import make_builders, make_task
    from mlddpg.evaluate.final import Evaluator
    from mlddpg.learn.nets import Actor, Critic

    torch.set_num_threads(1)
    params, k = Params(), 5
    gens = [torch_generator(s, "bench-eval") for s in range(k)]
    args = (k, 18, 2, 100, gens, True, 0.01)
    actor, critic = Actor(*args).eval(), Critic(*args).eval()
    ev = Evaluator("arm2", params, "unrelated", range(k), np.zeros(2), np.ones(2))
    vec = ev.batch
    loop = SeedBatch([make_task("arm2", params, "eval") for _ in range(k)],
                     [make_builders("arm2", params)["unrelated"] for _ in range(k)])
    model = build_model(params.arm2)
    datas = [mujoco.MjData(model) for _ in range(k)]

    def raw():
        for _ in range(params.arm2.episode_steps):
            for d in datas:
                mujoco.mj_step(model, d, nstep=params.arm2.substeps)

    def rollout(batch):
        ev.batch = batch
        ev.rollout(actor, critic)

    times = {"raw": [], "loop": [], "vec": []}
    for _ in range(repeats):  # interleaved
        for name, fn in (("raw", raw), ("loop", lambda: rollout(loop)), ("vec", lambda: rollout(vec))):
            t = time.perf_counter()
            fn()
            times[name].append(time.perf_counter() - t)
    med = {n: statistics.median(v) for n, v in times.items()}
    print(f"== evaluate (arm2, {k} seeds x {params.arm2.episode_steps} steps, one core) ==")
    print(f"MuJoCo alone (the floor) : {med['raw']:6.3f} s (median of {repeats})")
    print(f"seed by seed (SeedBatch) : {med['loop']:6.3f} s   {med['loop'] / med['raw']:.2f}x the floor")
    print(f"vectorised (arm batch)   : {med['vec']:6.3f} s   {med['vec'] / med['raw']:.2f}x the floor, "
          f"{med['loop'] / med['vec']:.2f}x faster than seed by seed")
    print(f"a 40,000-step run evaluates 400 times: {400 * med['vec']:.0f} s of evaluation per run")


_ALL_CORES = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else []


def _pin() -> None:
    """One core: the per-core figures the issues ask for."""
    if _ALL_CORES:
        os.sched_setaffinity(0, {_ALL_CORES[0]})



SPIN = "import time\nwhile True:\n    time.perf_counter()\n"  # one core's worth of someone else's job

# (name, threads, environment): two threads (the rule's choice at K = 10 before the busy-machine
# figure made one the default), the same with OpenMP's passive wait policy (idle threads sleep
# instead of spinning), and one thread
BUSY_CASES = (("2 threads", 2, {}),
              ("2 threads, OMP_WAIT_POLICY=PASSIVE", 2, {"OMP_WAIT_POLICY": "PASSIVE"}),
              ("1 thread", 1, {}))


def _busy_rate(threads: int, env: dict, busy: bool) -> float:
    """The compiled learning step at K = 10, with or without a second process spinning on the
    machine (not pinned: the scheduler places it, as it would another user's job)."""
    import subprocess

    spin = subprocess.Popen([sys.executable, "-c", SPIN],
                            preexec_fn=lambda: os.sched_setaffinity(0, _ALL_CORES or range(os.cpu_count()))) \
        if busy else None
    try:
        return _child("_learn", "10", "1", str(threads), env=env)
    finally:
        if spin is not None:
            spin.kill()
            spin.wait()


def bench_busy(rounds: int = 2) -> None:
    """Threads on a busy machine (one core taken by a spinning process): K = 10 compiled, every
    case quiet and busy, ``rounds`` interleaved rounds, medians. The engine rule's default may
    cost at most 1.5x against one thread there."""
    from mlddpg.learn import engine

    seen: dict = {(name, busy): [] for name, _, _ in BUSY_CASES for busy in (False, True)}
    for _ in range(rounds):
        for name, threads, env in BUSY_CASES:
            for busy in (False, True):
                seen[(name, busy)].append(_busy_rate(threads, env, busy))
    med = {key: statistics.median(v) for key, v in seen.items()}
    print(f"== learning updates on a busy machine (K = 10, compiled; {os.cpu_count()} cores, one "
          "taken by a spinning process) ==")
    one_busy = med[("1 thread", True)]
    for name, _, _ in BUSY_CASES:
        q, b = med[(name, False)], med[(name, True)]
        print(f"{name:36s}: quiet {q:7,.0f}  busy {b:7,.0f} seed-updates/s  (busy rounds: "
              f"{_rounds(seen[(name, True)])}); busy vs 1 thread busy: {b / one_busy:.2f}x")
    two = one_busy / med[("2 threads", True)]
    print(f"two threads when busy: {two:.2f}x slower than one; the 1.5x limit "
          f"{'holds' if two <= 1.5 else 'fails'} for them, so they are "
          f"{'fit' if two <= 1.5 else 'unfit'} for the default")
    threads = engine.choose(replace(Params().train, steps=10_000), 10).threads
    rule = next(name for name, n, env in BUSY_CASES if n == threads and not env)
    loss = one_busy / med[(rule, True)]
    print(f"the rule's default at K = 10: {rule}; target: it loses at most 1.5x against 1 thread "
          f"when busy: {'met' if loss <= 1.5 else 'NOT met'} ({loss:.2f}x)")


def _fqe_child(policies: int, seeds: int, compiled: bool, threads: int = 1) -> None:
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


def bench_fqe(rounds: int = 3) -> None:
    """FQE at 20 policies x 5 seeds as one batch (compiled) beside d3rlpy 2.8.1's FQE, which
    fits one policy at a time (benchmarks/speed/d3rlpy_fqe.py in its own venv), on 1 and on 2 threads
    each (the same count on both sides), interleaved rounds, medians."""
    from pathlib import Path

    here = Path(__file__).parent
    py, erd = here / ".venv-d3rlpy" / "bin" / "python", here.parent / "data" / "erd" / "arm2-s0.npz"
    ours, theirs = {1: [], 2: []}, {1: [], 2: []}
    for _ in range(rounds):
        for threads in (1, 2):
            if py.exists() and erd.exists():
                theirs[threads].append(_last_number([str(py), str(here / "d3rlpy_fqe.py"), str(erd),
                                                     "300", "3", str(threads)]))
            ours[threads].append(_child("_fqe", "20", "5", "1", str(threads)))
    print("== fitted Q evaluation (arm 30K o_unrelated, Q hidden [100, 100], batch 64) ==")
    for threads in (1, 2):
        rate = statistics.median(ours[threads])
        print(f"mlddpg FQE compiled, 20 policies x 5 seeds, {threads} thread(s): {rate:8,.0f} "
              f"policy-updates/s (rounds: {_rounds(ours[threads])})")
        if not theirs[threads]:
            print("(d3rlpy not run: `make bench-d3rlpy-env` and `make repro` (its ERD) first)")
            continue
        ref = statistics.median(theirs[threads])
        print(f"d3rlpy 2.8.1 FQE, one policy, {threads} thread(s)          : {ref:8,.0f} updates/s "
              f"(rounds: {_rounds(theirs[threads])})")
        print(f"at {threads} thread(s) each: {rate / ref:.1f}x d3rlpy")
    if theirs[1]:
        best = max((statistics.median(v), t) for t, v in ours.items())
        ref = max((statistics.median(v), t) for t, v in theirs.items())
        print(f"target >= 10x d3rlpy, each at its faster thread count (ours {best[1]}, d3rlpy's "
              f"{ref[1]}): {'met' if best[0] >= 10 * ref[0] else 'NOT met'} ({best[0] / ref[0]:.1f}x)")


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
    tr = _arm_transitions()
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


def _floor_child(k: int, threads: int, name: str, what: str = "products") -> None:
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


def bench_floor(rounds: int = 3) -> None:
    """The learning step's floor on this machine: its matrix products alone (``_floor_child``)
    against the whole compiled step at the same K and threads, beside SB3's DDPG and TD3
    ``train()`` on one thread, ``rounds`` interleaved rounds, medians: how far a learning step
    at batch 64 can go here whatever else it saves."""
    def rate(k, threads, name, what):
        if what in ("products", "bound"):
            return _child("_floor", str(k), str(threads), name, what)
        return _child_rate(k, True, threads, name)

    cases = [(*c, w) for c in FLOOR_CASES for w in ("bound", "products", "step")]
    base, seen = _with_sb3(cases, rate, rounds)
    sb3, sb3_td3 = base["DDPG"][0], base["TD3"][0]
    print("== the learning step's floor: its matrix products alone (obs 24, act 2, hidden 100, batch 64) ==")
    _print_sb3(base)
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


def _rss() -> int:
    """Resident bytes of this process (Linux /proc/self/statm)."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def _tiled_erd(n: int):
    """The arm's 30K ERD of `make repro` (collected here when missing) tiled to ``n`` rows: a
    loaded ERD file's arrays and layout at any size (the rates do not depend on the values)."""
    from pathlib import Path

    from mlddpg.data import erd as erd_mod

    path = Path("data/erd/arm2-s0.npz")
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


def _scale_child(k: int, n: int, width: int, steps: int) -> None:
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
    out = _last_line([sys.executable, __file__, "_scale", str(k), str(n), str(width), str(steps)])
    return [float(v) for v in out.split()]


def _processes(k: int) -> float:
    """K single-seed processes at once (one thread each), their rates summed."""
    import subprocess

    cmd = [sys.executable, __file__, "_scale", "1", "30000", "24", "2000"]
    procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True, preexec_fn=_every_core)
             for _ in range(k)]
    return sum(float(p.communicate()[0].strip().splitlines()[-1].split()[0]) for p in procs)


SCALE_K = (1, 2, 4, 10, 30, 64)
SCALE_N = (15_000, 90_000, 1_000_000)
SCALE_WIDTH = (18, 24, 192, 308)


def bench_scaling() -> None:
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


SECTIONS = {"collect": bench_collect, "octopus": bench_octopus, "learn": bench_learn,
            "evaluate": bench_evaluate, "online": bench_online, "busy": bench_busy, "fqe": bench_fqe,
            "floor": bench_floor, "scaling": bench_scaling}


def main() -> None:
    if sys.argv[1:2] == ["_learn"]:
        return _learn_child(int(sys.argv[2]), bool(int(sys.argv[3])), *map(int, sys.argv[4:5]),
                            *sys.argv[5:6])
    if sys.argv[1:2] == ["_scale"]:
        return _scale_child(*map(int, sys.argv[2:6]))
    if sys.argv[1:2] == ["_floor"]:
        return _floor_child(int(sys.argv[2]), int(sys.argv[3]), *sys.argv[4:6])
    if sys.argv[1:2] == ["_online"]:
        return _online_child(int(sys.argv[2]), sys.argv[3])
    if sys.argv[1:2] == ["_fqe"]:
        return _fqe_child(int(sys.argv[2]), int(sys.argv[3]), bool(int(sys.argv[4])), int(sys.argv[5]))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("sections", nargs="*", choices=[[], *SECTIONS], default=[])
    args = ap.parse_args()
    _pin()
    for name in args.sections or SECTIONS:
        SECTIONS[name]()


if __name__ == "__main__":
    np.seterr(all="raise")
    main()
