"""How the learning step runs: eager or compiled, on how many threads.

There is one learning step per learner (``learn.ddpg.learning_step``, ``learn.td3.learning_step``);
``compiled`` hands exactly that function (the named losses, their autograd gradients, Adam and
the soft updates) to ``torch.compile`` as one graph. Nothing here restates a loss or a gradient.

The rule (``train.engine: auto``; ``train.threads: 0`` is ``common.threads``' one thread rule)
reads only the run's configuration, never the machine's load or environment, so one command
gives the same numbers every time; a run records the choice in run.json and its checkpoint, and
a resume reuses it. Measured with
``python -m benchmarks.speed learn`` (README, "Benchmarks"): compiling costs about 15-25 s once and
pays from about 9,000 steps on at K = 10 (2.3 ms saved per step). The thread rule takes one
thread (``common.threads``; ``python -m benchmarks.speed busy``: two OpenMP threads on one free core
wait on each other at every small kernel of the step); ``train.threads: 2`` (or
``--threads 2``) opts in.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass

from mlddpg.common.threads import thread_count
from mlddpg.config.params import TrainConfig
from mlddpg.learn import ddpg

COMPILE_FROM_STEPS = 10000   # auto: compile runs of at least this many learning steps


@dataclass(frozen=True)
class Engine:
    compiled: bool
    threads: int

    def as_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> Engine:
        return cls(bool(d["compiled"]), int(d["threads"]))


def choose(cfg: TrainConfig, k: int) -> Engine:
    """The engine for K seeds and ``cfg.steps`` learning steps (explicit settings win)."""
    compiled = cfg.engine == "compiled" or (cfg.engine == "auto" and cfg.steps >= COMPILE_FROM_STEPS)
    return Engine(compiled, thread_count(None, cfg.threads))


def step_function(engine: Engine) -> Callable:
    """DDPG's ``(learner, batch, cfg) -> (critic loss, actor loss)`` for this engine."""
    return wrap(engine, ddpg, "learning_step")


def wrap(engine: Engine, module, name: str) -> Callable:
    """``module.name`` run eagerly (looked up at every call, so an edit of it takes effect) or
    compiled whole (``torch.compile``, one graph)."""
    if not engine.compiled:
        return lambda *args: getattr(module, name)(*args)
    import torch._dynamo
    import torch._inductor.config as inductor

    torch._dynamo.config.trace_autograd_ops = True  # autograd.grad inside the graph
    inductor.compile_threads = 1  # its worker processes would compete with training
    inductor.cpp_wrapper = True   # C++ calls the kernels: ~10% faster steps (benchmarks.speed learn)
    torch._dynamo.reset()         # a fresh trace of the current definitions
    return torch.compile(getattr(module, name), fullgraph=True)
