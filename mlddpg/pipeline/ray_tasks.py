"""The Ray side of `mlddpg sweep` (mlddpg/pipeline/sweep.py has the graph, the stage runner and the
writes): the task, the scheduling loop and the live view of stages waiting, running, done,
skipped and failed."""

from __future__ import annotations

import logging
import os
import shutil
import time
from collections.abc import Callable
from contextlib import AbstractContextManager
from dataclasses import dataclass, field
from pathlib import Path

import ray
from dvc.exceptions import DvcException

import mlddpg
from mlddpg.common.errors import UserError
from mlddpg.config.params import load_params
from mlddpg.pipeline import sweep as sw

# what the sweep's view is handed: watch() opens it, show(result, started) redraws it; the
# view itself (rich's live table) is the CLI's (cli/sweep.py)
Show = Callable[["SweepResult", dict[str, float]], None]
Watch = Callable[[], AbstractContextManager[Show]]


@ray.remote
def stage_task(key: str, calls: list[list[str]], refs: dict, outs: list[str]) -> sw.Ran:
    """One stage on whichever node Ray picks: inputs in, outputs back. The work folder stays
    only while the stage is unfinished: its worker died (the retry resumes from it) or a
    signal stopped it after a checkpoint (the next sweep of the same inputs resumes it)."""
    work = sw.work_folder(key)
    work.mkdir(parents=True, exist_ok=True)
    inputs = dict(zip(refs, ray.get(list(refs.values()))))
    keep = False
    try:
        return sw.run_in(work, calls, inputs, outs, str(Path(mlddpg.__file__).resolve().parent.parent))
    except (sw.StageInterrupted, KeyboardInterrupt):
        keep = True
        raise
    finally:
        if not keep:
            shutil.rmtree(work, ignore_errors=True)


@dataclass
class SweepResult:
    state: dict[str, str]
    errors: dict[str, str] = field(default_factory=dict)
    seconds: dict[str, float] = field(default_factory=dict)
    resumed: dict[str, list[str]] = field(default_factory=dict)

    def count(self, what: str) -> int:
        return sum(1 for s in self.state.values() if s == what)


def _start_ray(address: str | None) -> None:
    """A local Ray on this machine's cores, or the cluster at ``address``; the package travels
    to the workers (``py_modules``) so every node runs the driver's code. Ray's own logs go to
    its log folder, not the terminal."""
    quiet = {"log_to_driver": False, "logging_level": logging.ERROR,
             "runtime_env": {"py_modules": [mlddpg]}, "configure_logging": True,
             "include_dashboard": False}
    try:
        if address is None:
            ray.init(num_cpus=len(os.sched_getaffinity(0)), **quiet)
        else:
            ray.init(address=address, **quiet)
    except (ConnectionError, RuntimeError, ValueError) as exc:
        where = address or "a local Ray"
        raise UserError(f"cannot start {where}: {str(exc).splitlines()[0]}") from None


def _largest_node() -> int:
    """The most CPUs one node has: a stage asking for more would wait for ever."""
    return int(max((n["Resources"].get("CPU", 0) for n in ray.nodes() if n.get("Alive")),
                   default=1)) or 1


class _Inputs:
    """Each input file in Ray's object store once per content, shared by the tasks that read it."""

    def __init__(self):
        self.refs: dict[tuple[str, int, float], ray.ObjectRef] = {}

    def of(self, root: Path, inputs: dict[str, bytes]) -> dict[str, ray.ObjectRef]:
        out = {}
        for rel, blob in inputs.items():
            st = (root / rel).stat()
            k = (rel, st.st_size, st.st_mtime)
            if k not in self.refs:
                self.refs[k] = ray.put(blob)
            out[rel] = self.refs[k]
        return out


class _Sweep:
    def __init__(self, root: Path, stages: dict[str, sw.Stage], retries: int, repo):
        self.root, self.stages, self.retries, self.repo = root, stages, retries, repo
        self.params = load_params(root / sw.PARAMS)
        self.result = SweepResult({n: "waiting" for n in stages})
        self.running: dict[ray.ObjectRef, str] = {}
        self.started: dict[str, float] = {}
        self.keys: dict[str, str] = {}
        self.reran: set[str] = set()
        self.inputs = _Inputs()
        self.cpus = _largest_node()

    def _schedule(self) -> None:
        state = self.result.state
        progress = True
        while progress:
            progress = False
            for name in [n for n, s in state.items() if s == "waiting"]:
                ups = {state[u] for u in self.stages[name].upstream if u in state}
                if ups & {"failed", "blocked"}:
                    state[name], progress = "blocked", True
                elif ups <= {"done", "skipped"}:
                    self._start(name)
                    progress = True

    def _start(self, name: str) -> None:
        """Run the stage if it is out of date: by DVC's status at the start, or, once a stage it
        depends on reran, by DVC's verdict now (identical upstream outputs skip it, as in
        `dvc repro`)."""
        stage = self.stages[name]
        fresh = stage.upstream & self.reran
        if not (sw.changed_now(self.repo, name) if fresh else stage.changed):
            self.result.state[name] = "skipped"
            return
        task = stage_task.options(num_cpus=min(sw.cpus(stage, self.params), self.cpus),
                                  max_retries=self.retries, name=name)
        inputs = sw.read_inputs(self.root, stage)  # read once: the key and the task's inputs
        self.keys[name] = stage.key(self.root, inputs)
        ref = task.remote(self.keys[name], stage.calls, self.inputs.of(self.root, inputs), stage.outs)
        self.running[ref] = name
        self.started[name] = time.time()
        self.result.state[name] = "running"

    def _finish(self, ref: ray.ObjectRef) -> None:
        name = self.running.pop(ref)
        self.result.seconds[name] = time.time() - self.started[name]
        try:
            ran = ray.get(ref)
        except ray.exceptions.RayTaskError as exc:
            cause = exc.cause if isinstance(exc.cause, Exception) else exc
            self._fail(name, str(cause).strip().splitlines()[-1] if str(cause).strip() else repr(cause))
            return
        except ray.exceptions.RayError as exc:
            self._fail(name, f"{type(exc).__name__} (Ray gave up on the task)")
            return
        if self.stages[name].key(self.root) != self.keys[name]:
            self._fail(name, "its inputs, code or params.yaml changed while it ran: not recorded")
            return
        try:
            with sw.deferred_interrupt():
                sw.write_outputs(self.root, self.stages[name], ran.files)
                sw.commit(self.repo, name)
        except (OSError, UserError, DvcException) as exc:
            self._fail(name, f"writing its outputs: {exc}")
            return
        if ran.resumed:
            self.result.resumed[name] = ran.resumed
        self.reran.add(name)
        self.result.state[name] = "done"

    def _fail(self, name: str, why: str) -> None:
        self.result.state[name] = "failed"
        self.result.errors[name] = why

    def run(self, watch: Watch) -> SweepResult:
        with watch() as show:
            show(self.result, self.started)
            self._schedule()
            while self.running:
                try:
                    done, _ = ray.wait(list(self.running), num_returns=1, timeout=0.5)
                except KeyboardInterrupt:  # Ctrl-C or SIGTERM: the running stages checkpoint first
                    self._stop_running()
                    raise
                for ref in done:
                    self._finish(ref)
                    self._schedule()
                show(self.result, self.started)
            show(self.result, self.started)
        return self.result

    def _stop_running(self, grace: float = 120.0) -> None:
        """Interrupt every running task (``sweep.run_in`` forwards it to its stage as SIGTERM,
        so a training stage writes a checkpoint) and give them ``grace`` seconds to end."""
        for ref in self.running:
            ray.cancel(ref)
        ray.wait(list(self.running), num_returns=len(self.running), timeout=grace)


def run_sweep(root: Path, watch: Watch, address: str | None = None, only: str | None = None,
              retries: int = 2) -> SweepResult:
    """Every out-of-date stage of ``root``'s dvc.yaml (or those ``only`` selects) as Ray tasks,
    shown through ``watch`` (``Watch``) while they run."""
    stages = sw.load_stages(root, only)
    if not any(s.changed for s in stages.values()):  # everything is up to date: no Ray needed
        return SweepResult({n: "skipped" for n in stages})
    _start_ray(address)
    try:
        with sw.open_repo(root) as repo:
            return _Sweep(root, stages, retries, repo).run(watch)
    finally:
        ray.shutdown()
