"""`mlddpg sweep`: the pipeline of dvc.yaml as Ray tasks, on this machine or a Ray cluster.

The stage graph is DVC's own (``dvc.repo.Repo(...).index``): the sweep runs exactly the
stages, commands and dependencies that `dvc repro` would, side by side where the graph allows.

- A stage is out of date when DVC's status says so or when a stage it depends on reran; the
  others are skipped, as `dvc repro` skips them.
- Each stage is one task. The task gets the stage's data inputs and params.yaml as bytes (no
  shared filesystem), writes them into a node-local work folder, runs the stage's command
  there (each ``&&``-chained `mlddpg` call in order, in a subprocess of this Python: the CLI
  itself, no second copy of its logic), and returns every output as bytes.
- The driver writes the outputs atomically at the paths `dvc repro` uses and records the stage
  in dvc.lock (``dvc commit``), so `dvc repro` afterwards reruns nothing.
- A task asks Ray for the threads its stage uses (``cpus``: the one thread rule,
  ``common.threads.thread_count``, of each call, plus train's evaluation workers).
- A task whose worker dies is retried (Ray's ``max_retries``); the work folder is keyed by the
  stage's command and inputs, so a retry on the same node finds the run's last checkpoint
  and continues it with ``--resume`` (bit-identical to an uninterrupted run).
"""

from __future__ import annotations

import contextlib
import fnmatch
import hashlib
import logging
import os
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from mlddpg.common.atomic import atomic_open
from mlddpg.common.errors import UserError
from mlddpg.common.interrupts import deferred_stop, handling
from mlddpg.common.threads import thread_count
from mlddpg.config.params import Params
from mlddpg.learn import checkpoint as checkpoints

CODE = "mlddpg"  # deps under the package travel as code (the workers run the same package)
PARAMS = "params.yaml"
WORK_ROOT = "mlddpg-sweep"
PARENT_ENV = "MLDDPG_PARENT_PID"  # a stage's subprocess dies with the task's worker


@dataclass
class Stage:
    """One stage of the graph: its command split into CLI calls, data inputs and outputs."""

    name: str
    calls: list[list[str]]
    deps: list[str]
    outs: list[str]
    upstream: set[str] = field(default_factory=set)
    changed: bool = True
    code: list[str] = field(default_factory=list)

    def key(self, root: Path, inputs: dict[str, bytes] | None = None) -> str:
        """The stage's work-folder name: the project's folder, the command, its inputs with
        params.yaml (``inputs``: as ``read_inputs`` returned them, else read now) and its code.
        A retry finds the folder again; a changed input or code never resumes it, and another
        clone never shares it."""
        inputs = read_inputs(root, self) if inputs is None else inputs
        h = hashlib.sha256(str(root.resolve()).encode() + repr(self.calls).encode())
        for rel, blob in sorted(inputs.items()):
            h.update(rel.encode() + b"\0" + blob)
        for path in sorted(root / d for d in self.code):
            for f in _files(Path(path)):
                h.update(str(f.relative_to(root)).encode() + b"\0" + f.read_bytes())
        return f"{self.name.replace('@', '_')}-{h.hexdigest()[:16]}"


SHELL = {">", ">>", "<", "|", "||", ";", "&", "2>", "2>&1", "&>"}


def calls_of(cmd: str | list[str]) -> list[list[str]]:
    """A stage command as its `mlddpg` calls: ``a && b`` (or a list of commands) ->
    [[a...], [b...]]. Anything a shell would do beyond ``&&`` is refused."""
    out: list[list[str]] = [[]]
    for part in ([cmd] if isinstance(cmd, str) else list(cmd)):
        if out[-1]:
            out.append([])
        for token in shlex.split(part):
            if token == "&&":
                out.append([])
            elif token in SHELL or "$" in token or token.startswith((">", "<", "|")):
                raise UserError(f"stage command {cmd!r}: the sweep runs plain `mlddpg` calls "
                                f"chained with && (not {token!r})")
            else:
                out[-1].append(token)
    if any(not c or c[0] != "mlddpg" for c in out):
        raise UserError(f"stage command {cmd!r}: the sweep runs `mlddpg` calls chained with && only")
    return out


def _files(path: Path) -> list[Path]:
    """The files of a dependency or output, without Python's and numba's caches and the run
    folder locks (what the project's .dvcignore leaves out: no stage reads them)."""
    if path.is_dir():
        return sorted(p for p in path.rglob("*") if p.is_file() and "__pycache__" not in p.parts
                      and p.suffix != ".pyc" and p.name != ".lock")
    return [path] if path.is_file() else []


def load_stages(root: Path, only: str | None = None) -> dict[str, Stage]:
    """The stage graph of ``root``'s dvc.yaml with DVC's status; ``only``: a glob over stage
    names, which keeps the matching stages and what they depend on."""
    from dvc.exceptions import DvcException

    try:
        with open_repo(root) as repo:
            stages = {st.addressing: _stage(root, st, repo.index.graph)
                      for st in repo.index.stages if st.cmd}
            status = repo.status()
    except DvcException as exc:
        raise UserError(f"dvc: {str(exc).splitlines()[0]}") from None
    for name, stage in stages.items():
        stage.changed = name in status
    if only is not None:
        keep = {n for n in stages if fnmatch.fnmatchcase(n, only)}
        if not keep:
            raise UserError(f"--only {only!r} matches no stage of dvc.yaml")
        todo = list(keep)
        while todo:
            for up in stages[todo.pop()].upstream - keep:
                keep.add(up)
                todo.append(up)
        stages = {n: s for n, s in stages.items() if n in keep}
    return stages


def _stage(root: Path, st, graph) -> Stage:
    """Our view of one DVC stage (edges of DVC's graph point to the stages it depends on)."""
    if Path(st.wdir).resolve() != root.resolve():
        raise UserError(f"stage {st.addressing}: the sweep runs stages of the root dvc.yaml only "
                        f"(it has wdir {st.wdir})")
    paths = [d.def_path for d in st.deps]
    return Stage(st.addressing, calls_of(st.cmd), [d for d in paths if not _is_code(d)],
                 [o.def_path for o in st.outs],
                 {u.addressing for u in graph.successors(st) if u.cmd},
                 code=[d for d in paths if _is_code(d)])


def changed_now(repo, name: str) -> bool:
    """DVC's own verdict on the stage now (after what it depends on has been recorded)."""
    with repo.lock:
        stage = repo.stage.collect(name)[0]
        return bool(stage.changed())


def _is_code(path: str) -> bool:
    return path == CODE or path.startswith(CODE + "/")


def _option(call: list[str], name: str) -> str | None:
    flag = f"--{name}"
    return call[call.index(flag) + 1] if flag in call[:-1] else None


def cpus(stage: Stage, params: Params) -> int:
    """Threads the stage's heaviest call uses: ``common.threads.thread_count`` of its
    ``--threads`` and params setting (train: plus its evaluation worker processes)."""
    need = 1
    settings = {"train": params.train.threads, "pretrain": params.pretrain.threads,
                "eval": params.eval.threads, "fqe": params.fqe.threads}
    for call in stage.calls:
        command = call[1] if len(call) > 1 else ""
        if command not in settings:
            continue
        flag = _option(call, "threads")
        n = thread_count(None if flag is None else int(flag), settings[command])
        need = max(need, n + (params.train.eval_workers if command == "train" else 0))
    return need


def _resumable(call: list[str], work: Path) -> list[str]:
    """A retried training call continues the checkpoint the earlier attempt left."""
    out = _option(call, "out")
    if call[1:2] == ["train"] and out and checkpoints.exists(work / out) and "--resume" not in call:
        return [*call, "--resume"]
    return call


@dataclass
class Ran:
    """What a stage's task sends back: its output files and the calls it resumed."""

    files: dict[str, bytes]
    resumed: list[str]


def run_in(work: Path, stage_calls: list[list[str]], inputs: dict[str, bytes],
           outs: list[str], pythonpath: str) -> Ran:
    """Run a stage's calls in ``work`` (a task's body): write the inputs, run each call as
    ``python -m mlddpg ...`` (which dies with this process: ``mlddpg._die_with_parent``),
    return every output file's bytes by relative path."""
    for rel, blob in inputs.items():
        path = work / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(blob)
    # Ray sets OMP_NUM_THREADS per task; no stage reads it (common/threads.py), so the sweep
    # and the pipeline compute the same bits
    env = dict(os.environ) | {"PYTHONPATH": pythonpath, PARENT_ENV: str(os.getpid())}
    resumed = []
    for call in stage_calls:
        call = _resumable(call, work)
        if call[-1] == "--resume":
            resumed.append(shlex.join(call[:-1]))
        code, stderr = _run_call([sys.executable, "-m", "mlddpg", *call[1:]], work, env)
        if code in (128 + signal.SIGINT, 128 + signal.SIGTERM):
            raise StageInterrupted(f"`{shlex.join(call)}` was interrupted and kept its checkpoint")
        if code != 0:
            tail = (stderr.strip().splitlines() or ["(no output)"])[-1]
            raise StageFailed(f"`{shlex.join(call)}` exited {code}: {tail}")
    result = {}
    for rel in outs:
        for f in _files(work / rel):
            result[str(f.relative_to(work))] = f.read_bytes()
        if not (work / rel).exists():
            raise StageFailed(f"the stage did not write its output {rel}")
    return Ran(result, resumed)


def _run_call(argv: list[str], work: Path, env: dict) -> tuple[int, str]:
    """One `mlddpg` call of a stage; SIGTERM to this process, or an interrupt of the task
    (``ray.cancel``), reaches the call as SIGTERM, so a training run checkpoints first."""
    proc = subprocess.Popen(argv, cwd=work, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    with handling((signal.SIGTERM,), lambda *_: proc.send_signal(signal.SIGTERM)):
        try:
            _, stderr = proc.communicate()
        except KeyboardInterrupt:
            proc.send_signal(signal.SIGTERM)
            proc.communicate()
            raise
    return proc.returncode, stderr


class StageFailed(Exception):
    """A stage's command failed (not retried: it would fail again)."""


class StageInterrupted(Exception):
    """A stage's call was stopped by a signal after it checkpointed: its work folder stays, so
    the next sweep of the same inputs resumes it."""


def work_folder(key: str) -> Path:
    """The node-local folder a stage runs in ($MLDDPG_SWEEP_WORK, default $TMPDIR/mlddpg-sweep)."""
    base = os.environ.get("MLDDPG_SWEEP_WORK") or str(Path(tempfile.gettempdir()) / WORK_ROOT)
    return Path(base) / key


def write_outputs(root: Path, stage: Stage, files: dict[str, bytes]) -> None:
    """Each output atomically at its path; a folder output is built beside its target and
    swapped in whole."""
    folders = [rel for rel in stage.outs if any(f.startswith(rel.rstrip("/") + "/") for f in files)]
    for rel, blob in files.items():
        top = next((d for d in folders if rel.startswith(d.rstrip("/") + "/")), None)
        target = root / rel if top is None else root / (top + ".sweep-new") / rel[len(top) + 1:]
        target.parent.mkdir(parents=True, exist_ok=True)
        with atomic_open(target) as f:
            f.write(blob)
    for rel in folders:
        new, old, final = root / (rel + ".sweep-new"), root / (rel + ".sweep-old"), root / rel
        if final.exists():
            os.replace(final, old)
        os.replace(new, final)
        shutil.rmtree(old, ignore_errors=True)


@contextlib.contextmanager
def deferred_interrupt():
    """Ctrl-C waits until the block is done (an output and its dvc.lock entry stay together)."""
    with deferred_stop((signal.SIGINT,)) as stop:
        yield
    if stop.signum is not None:
        raise KeyboardInterrupt


def read_inputs(root: Path, stage: Stage) -> dict[str, bytes]:
    """The stage's data inputs and params.yaml, by relative path."""
    out = {PARAMS: (root / PARAMS).read_bytes()}
    for dep in stage.deps:
        for f in _files(root / dep):
            out[str(f.relative_to(root))] = f.read_bytes()
    return out


def open_repo(root: Path):
    """DVC's repository object for ``root`` (a context manager), quiet about each lock update."""
    from dvc.repo import Repo

    logging.getLogger("dvc").setLevel(logging.WARNING)  # no "Updating lock file" per stage
    return Repo(str(root))


def commit(repo, name: str) -> None:
    """Record a finished stage in dvc.lock (and DVC's cache), as `dvc repro` would have."""
    repo.commit(name, force=True)
