"""The learning curve's evaluations, inline or shared with a worker process on the other core.

Both paths run the same single-threaded rollout, so the curve is the same bit for bit
whoever evaluated which step.
"""

from __future__ import annotations

import copy
import os
import pickle
import queue
import signal
from collections.abc import Sequence

import numpy as np
import torch

from mlddpg.common.threads import EVALUATION_THREADS, setup_threads
from mlddpg.config.params import Params
from mlddpg.evaluate.rollout import Evaluator
from mlddpg.learn.nets import Actor, Critic


def _compact(module: torch.nn.Module) -> torch.nn.Module:
    """A copy that owns just its own tensors, so the snapshot pickles nothing it shares with
    the trainer (the worker evaluates exactly this step's weights)."""
    out = copy.deepcopy(module)
    for p in out.parameters():
        p.data = p.data.clone()
    for sub in out.modules():
        for name, b in sub._buffers.items():
            if b is not None:
                sub._buffers[name] = b.clone()
    return out


def _evaluation_worker(jobs, done, args: tuple, threads: int) -> None:
    """Child process of a CurveEvaluator: one Evaluator, snapshots in, summaries out."""
    for s in (signal.SIGINT, signal.SIGTERM):  # the trainer checkpoints on them and closes us
        signal.signal(s, signal.SIG_IGN)
    parent = os.getppid()
    setup_threads(threads)
    *evaluator_args, gamma, bound = args
    evaluator = Evaluator(*evaluator_args)
    while True:
        try:
            msg = jobs.get(timeout=1.0)
        except queue.Empty:
            if os.getppid() != parent:  # the trainer died (SIGKILL): so do we
                return
            continue
        if msg is None:
            return
        step, actor, critic = pickle.loads(msg)
        try:
            out = pickle.dumps((step, evaluator.rollout(actor, critic).summary(gamma, bound), None))
        except Exception as exc:  # hand it to the trainer, which raises it; never hang
            try:
                out = pickle.dumps((step, None, exc))
            except Exception:  # an exception that does not pickle: its message then
                out = pickle.dumps((step, None, RuntimeError(f"{type(exc).__name__}: {exc}")))
        done.put(out)  # pickled here, so the queue's feeder thread cannot fail on it


class CurveEvaluator:
    """The learning curve's evaluations (every ``eval_interval`` learning steps).

    ``workers`` = 0: each evaluation runs inline, in the trainer. ``workers`` = 1: a worker
    process on the other core evaluates the snapshots handed to it, one after another, with up
    to ``depth`` waiting; while that many wait, the trainer evaluates the next one itself. So
    the worker never idles while there is work, and the trainer takes the excess when
    evaluating costs more than training between two evaluations.

    Snapshots are pickled at ``submit`` time, so the worker evaluates exactly the policy of that
    step; both paths run the same single-threaded rollout, so the curve is the same bit for bit
    whoever evaluated which step, and ``results`` hands them back in step order.
    """

    depth = 2

    def __init__(self, env: str, params: Params, obs_type: str, seeds: Sequence[int],
                 action_mean: np.ndarray, action_std: np.ndarray, gamma: float, bound: float,
                 workers: int = 0, threads: int = EVALUATION_THREADS, reference: str = "eval",
                 warmup: int = 0):
        self.gamma, self.bound = gamma, bound
        self.done: list[tuple[int, np.ndarray]] = []
        self.waiting: list[int] = []  # steps handed to the worker, oldest first
        self.here = self.sent = 0     # evaluations the trainer ran itself / handed over
        self.proc = None
        self.inline = Evaluator(env, params, obs_type, seeds, action_mean, action_std, reference, warmup)
        if workers == 0:
            return
        import multiprocessing as mp

        ctx = mp.get_context("spawn")
        # Queues write from a feeder thread: handing over a snapshot never blocks training.
        self.jobs, self.finished = ctx.Queue(), ctx.Queue()
        args = (env, params, obs_type, list(seeds), np.asarray(action_mean), np.asarray(action_std),
                reference, warmup, gamma, bound)
        self.proc = ctx.Process(target=_evaluation_worker,
                                args=(self.jobs, self.finished, args, threads), daemon=True)
        self.proc.start()

    def _evaluate_here(self, step: int, actor: Actor, critic: Critic) -> None:
        threads = torch.get_num_threads()
        if threads != EVALUATION_THREADS:  # as in the worker's rollout: the same numbers
            torch.set_num_threads(EVALUATION_THREADS)
        try:
            self.done.append((step, self.inline.rollout(actor, critic).summary(self.gamma, self.bound)))
        finally:
            if threads != EVALUATION_THREADS:
                torch.set_num_threads(threads)
        self.here += 1

    def submit(self, step: int, actor: Actor, critic: Critic) -> None:
        if self.proc is not None:
            self._poll()
            if len(self.waiting) < self.depth:  # the worker takes it
                self.jobs.put(pickle.dumps((step, _compact(actor), _compact(critic))))
                self.waiting.append(step)
                self.sent += 1
                return
        self._evaluate_here(step, actor, critic)

    def _receive(self, block: bool) -> bool:
        while True:
            try:
                msg = self.finished.get(timeout=1.0) if block else self.finished.get_nowait()
                break
            except queue.Empty:
                if not self.proc.is_alive():
                    raise RuntimeError("the evaluation worker died") from None
                if not block:
                    return False
        step, summary, error = pickle.loads(msg)
        self.waiting.remove(step)
        if error is not None:
            raise error
        self.done.append((step, summary))
        return True

    def _poll(self) -> None:
        while self.waiting and self._receive(block=False):
            pass

    def results(self, wait: bool = False) -> list[tuple[int, np.ndarray]]:
        """Finished (step, summary) pairs since the last call, in step order, up to the oldest
        evaluation still running in the worker; ``wait`` for all of them."""
        if self.proc is not None:
            while wait and self.waiting:
                self._receive(block=True)
            self._poll()
        limit = self.waiting[0] if self.waiting else None
        ready = sorted((d for d in self.done if limit is None or d[0] < limit), key=lambda d: d[0])
        self.done = [d for d in self.done if limit is not None and d[0] >= limit]
        return ready

    def close(self) -> None:
        if self.proc is not None:
            if self.proc.is_alive():
                self.jobs.put(None)
                self.proc.join(timeout=10)
            if self.proc.is_alive():
                self.proc.kill()
                self.proc.join()
            for q in (self.jobs, self.finished):
                q.cancel_join_thread()  # never wait on a feeder thread for a dead reader
                q.close()
            self.proc = None


class NoEvaluation:
    """The learning curve of data without a plant to evaluate on (a Minari dataset that names
    no env): no evaluations, curve.csv holds its header only."""

    here = sent = 0

    def submit(self, step: int, actor, critic) -> None:
        pass

    def results(self, wait: bool = False) -> list:
        return []

    def close(self) -> None:
        pass
