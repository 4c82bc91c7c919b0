"""What the sections share: median rates, interleaved rounds, pinning to one core, child
processes (``python -m benchmarks.speed _learn ...``) started on every core, the SB3 reference
in .venv-sb3 and the arm's transitions."""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

from mlddpg.config.params import Params
from mlddpg.data import collect

HERE = Path(__file__).resolve().parent  # benchmarks/speed: the references' children
ROOT = HERE.parents[1]  # the repository: the children's cwd, the venvs and data/ beside it
ALL_CORES = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else []


def pin() -> None:
    """One core: the per-core figures the issues ask for."""
    if ALL_CORES:
        os.sched_setaffinity(0, {ALL_CORES[0]})


def every_core() -> None:
    """A child's start: every core (OpenMP binds its threads to the mask it starts with)."""
    os.sched_setaffinity(0, ALL_CORES or range(os.cpu_count()))


def median_rate(fn, n_items: int, repeats: int) -> list[float]:
    rates = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        rates.append(n_items / (time.perf_counter() - t))
    return rates


def arm_transitions():
    from mlddpg.data.replay import Transitions

    return Transitions.from_erd(collect.collect(Params(), "arm2", 30_000, seed=0), "redundant")  # 24, 2


def speed_cmd(*args: str) -> list[str]:
    """``python -m benchmarks.speed ARGS`` (run with cwd ``ROOT``)."""
    return [sys.executable, "-m", "benchmarks.speed", *args]


def run_child(*args: str, env: dict | None = None) -> float:
    """One configuration (``python -m benchmarks.speed _learn|_online ...``) in a fresh process
    started on every core (OpenMP binds its threads to the mask it starts with); its last
    printed number."""
    return last_number(speed_cmd(*args), env)


def last_line(cmd: list[str], env: dict | None = None) -> str:
    """Run ``cmd`` started on every core; the last line it prints."""
    out = subprocess.run(cmd, capture_output=True, text=True, check=True, cwd=ROOT,
                         env=None if env is None else os.environ | env, preexec_fn=every_core)
    return out.stdout.strip().splitlines()[-1]


def last_number(cmd: list[str], env: dict | None = None) -> float:
    """Run ``cmd`` started on every core; the last number it prints."""
    return float(last_line(cmd, env))


def sb3(*args: str) -> float | None:
    """``sb3_ddpg.py ARGS`` in .venv-sb3 (None, with a hint, where it cannot run)."""
    py = ROOT / ".venv-sb3" / "bin" / "python"
    if not py.exists():
        print("(SB3 not installed: `make bench-sb3-env` creates .venv-sb3)")
        return None
    out = subprocess.run([str(py), str(HERE / "sb3_ddpg.py"), *args], capture_output=True, text=True)
    if out.returncode != 0:  # e.g. a venv made before it installed the project
        print(f"(SB3 failed: {(out.stderr.strip().splitlines() or ['?'])[-1]}; "
              "`.venv-sb3/bin/pip install -e .` installs mlddpg there)")
        return None
    return float(out.stdout.strip().splitlines()[-1])


def interleaved(cases, rate, sb3, rounds: int) -> tuple[float | None, list[float], dict]:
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


def with_sb3(cases, rate, rounds: int) -> tuple[dict, dict]:
    """``rounds`` interleaved rounds of SB3's DDPG, SB3's TD3 and every case (``rate(*case)``):
    SB3's {"DDPG": (median, rounds), "TD3": (median, rounds)} (median None without SB3) and
    each case's rounds."""
    every = (*cases, SB3_TD3)
    ref_median, ref, seen = interleaved(every, lambda *c: sb3("td3", "1000", "3") if c == SB3_TD3
                                        else rate(*c), lambda: sb3("1000", "3"), rounds)
    td3 = [v for v in seen.pop(SB3_TD3) if v is not None]
    return {"DDPG": (ref_median, ref), "TD3": (statistics.median(td3) if td3 else None, td3)}, seen


def print_sb3(sb3: dict, pad: str = "") -> None:
    for name, (v, rs) in sb3.items():
        if v:
            print(f"SB3 {name:4s} train(), 1 thread{pad} : {v:8,.0f} updates/s (rounds: {listed(rs)})")


def listed(rates: list[float]) -> str:
    """A case's rounds, as the tables print them."""
    return ", ".join(f"{v:,.0f}" for v in rates)
