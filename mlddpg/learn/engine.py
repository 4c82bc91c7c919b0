"""How the learning step runs: eager or compiled, on how many threads.

There is one learning step, ``learn.ddpg.learning_step``; ``compiled`` hands exactly that function
(the named losses, their autograd gradients, Adam and the soft updates) to ``torch.compile``
as one graph. Nothing here restates a loss or a gradient.

The rule (``train.engine: auto``, ``train.threads: 0``) reads only the run's configuration,
never the machine's load, so one command gives the same numbers every time; a run records the
choice in run.json and its checkpoint, and a resume reuses it. Measured with
``benchmarks/bench.py learn`` (README, "Benchmarks"): compiling costs about 15-25 s once and
pays from about 9,000 steps on at K = 10 (2.3 ms saved per step); a second thread pays from
about 4 seeds on, unless an evaluation worker process takes the second core.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass

from mlddpg.config.params import TrainConfig
from mlddpg.learn import ddpg

COMPILE_FROM_STEPS = 10000   # auto: compile runs of at least this many learning steps
TWO_THREADS_FROM_SEEDS = 4   # auto: two threads for at least this many seeds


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
    if cfg.threads > 0:
        return Engine(compiled, cfg.threads)
    # an evaluation worker (train.eval_workers = 1) has the second core: two training threads
    # beside it oversubscribe a 2-core machine (measured: several times slower)
    two = k >= TWO_THREADS_FROM_SEEDS and cfg.eval_workers == 0
    return Engine(compiled, 2 if two else 1)


def step_function(engine: Engine) -> Callable:
    """``(learner, batch, cfg) -> (critic loss, actor loss)`` for this engine."""
    if not engine.compiled:
        return lambda lr, batch, cfg: ddpg.learning_step(lr, batch, cfg)  # looked up per call
    import torch._dynamo
    import torch._inductor.config as inductor

    torch._dynamo.config.trace_autograd_ops = True  # autograd.grad inside the graph
    inductor.compile_threads = 1  # its worker processes would compete with training
    inductor.cpp_wrapper = True   # C++ calls the kernels: ~10% faster steps (bench.py learn)
    torch._dynamo.reset()         # a fresh trace of the current definitions
    return torch.compile(ddpg.learning_step, fullgraph=True)
