"""The training loop of DDPG and ML-DDPG (one loop; the paper's Sec. IV), for every learner
of ``config.learners.LEARNERS`` (DDPG, TD3, TD3+BC: ``learn.learners``).

The caller (``build.training.train_in``) hands in everything the loop needs: the data source
(a fixed ERD, ``data.replay.Transitions``, or data that grows while the run learns,
``learn.online_learning.OnlineSource``), the layer 1 to freeze (the ``layer1`` seam: None
for DDPG, a pre-trained or random layer for ML-DDPG and its control) and the learning curve's
evaluator (any object with ``submit``, ``results`` and ``close``;
``build.offline_run.curve_evaluator`` builds ``evaluate.during_training.CurveEvaluator`` on the
run's plant). The loop imports no simulator. It writes into the run folder: curve.csv (every eval_interval
steps), checkpoint.pt (every checkpoint_interval steps, with the source's state), policy.pt and
run.json at the end, and with ``train.snapshot_interval`` the policy every so many steps
(policies/step-<n>.pt, for `mlddpg fqe`).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

import torch

import mlddpg
from mlddpg.common.errors import Interrupted, TrainingDiverged
from mlddpg.common.interrupts import StopRequest, deferred_stop
from mlddpg.common.schema import to_dict
from mlddpg.common.threads import setup_threads
from mlddpg.config.learners import learner as learner_entry
from mlddpg.config.params import NetworkConfig, TrainConfig
from mlddpg.learn import checkpoint as checkpoints
from mlddpg.learn import engine as engines
from mlddpg.learn import learners  # the kinds the registry names (train stages depend on them)
from mlddpg.learn.ddpg import Learner
from mlddpg.learn.member_values import MemberValues
from mlddpg.learn.policy_file import save_policy
from mlddpg.runs import layout
from mlddpg.runs.curve import write_curve
from mlddpg.runs.spec import TIMING, RunSpec, write_run_json, write_timing


class Source(Protocol):
    """Where the mini-batches come from. ``advance`` runs before every learning step (a fixed
    ERD does nothing; an online source steps its environments); its state joins checkpoints.
    A source that learns as well (online ML-DDPG's model network) may have ``set_engine``,
    called with the run's engine before the first step."""

    obs: object                  # the initial observations, (N, n), per seed (K, N, n) or per
                                 # member a tuple of (N_k, n) (batch-norm statistics, shapes)
    action_mean: object
    action_std: object

    def action_dim(self) -> int: ...
    def advance(self, learner: Learner, step: int) -> None: ...
    def sample(self, gens, batch_size: int): ...
    def state(self) -> dict: ...
    def load_state(self, state: dict) -> None: ...
    def save(self, out: Path) -> None: ...   # what the run folder keeps of the data, if anything


class CurveEvaluation(Protocol):
    """What the loop needs of the learning curve's evaluations."""

    def submit(self, step: int, actor, critic) -> None: ...
    def results(self, wait: bool = False) -> list: ...
    def close(self) -> None: ...


@dataclass(frozen=True)
class Run:
    """One training run: identity, hyperparameters and the plant its data came from."""

    spec: RunSpec
    train: TrainConfig
    network: NetworkConfig
    plant: dict
    online: dict | None = None   # learning while collecting: its settings (learn/online_learning.py)
    learner_settings: dict = field(default_factory=dict)  # the learner's params sections (td3, td3bc)
    members: tuple[dict, ...] | None = None  # a batch of members (config.members): each one's record
    values: MemberValues | None = field(default=None, compare=False)  # the members' values

    def labels(self) -> tuple[int, ...]:
        """What curve.csv's seed column holds: the seeds, or for a batch of members (whose
        seeds may repeat) each member's index."""
        return tuple(range(len(self.members))) if self.members is not None else self.spec.seeds

    def _extras(self) -> dict:
        """The online settings and the learner's sections, where the run has them."""
        return (({} if self.online is None else {"online": self.online}) | self.learner_settings
                | ({} if self.members is None else {"members": list(self.members)}))

    def identity(self) -> dict:
        """What a checkpoint must match to be resumed (where evaluations run and which policies
        are kept change nothing)."""
        train = {k: v for k, v in to_dict(self.train).items()
                 if k not in ("eval_workers", "snapshot_interval")}
        return {"run": self.spec.as_dict(), "train": train, "network": to_dict(self.network),
                "plant": self.plant} | self._extras()

    def record(self, engine: engines.Engine) -> dict:
        return {"train": to_dict(self.train), "network": to_dict(self.network),
                "plant": self.plant, "engine": engine.as_dict()} | self._extras()


def _check_finite(seeds, step: int, **losses: torch.Tensor) -> None:
    for name, v in losses.items():
        bad = ~torch.isfinite(v)
        if bad.any():
            seed = seeds[int(torch.nonzero(bad)[0, 0])]
            raise TrainingDiverged(f"{name} loss is {v[bad][0].item()} for seed {seed} at learning "
                                   f"step {step}; the last good checkpoint is kept")


@dataclass
class _State:
    learner: Learner
    engine: engines.Engine
    step: int
    rows: list


@dataclass(frozen=True)
class Resume:
    """How a run starts: afresh, or from its folder's checkpoint (``learn.checkpoint``)."""

    resume: bool = False
    code: dict | None = None           # the learning code's identity, recorded and checked
    allow_code_change: bool = False
    notify: Callable[[str], None] | None = None   # e.g. "resuming from the previous checkpoint"


def _start(run: Run, tr: Source, out: Path, layer1, how: Resume, attach) -> _State:
    make = learner_entry(run.train.learner).load().make
    values = run.values if run.values is not None else \
        learners.run_values(run.spec.seeds, run.train, run.learner_settings)
    obs_dim = (tr.obs[0] if isinstance(tr.obs, tuple) else tr.obs).shape[-1]
    learner = make(obs_dim, tr.action_dim(), run.spec.seeds, run.network, run.train, layer1,
                   tr.obs, values)
    if attach is not None:
        learner = attach(learner)
    if how.resume and checkpoints.exists(out):
        ck = checkpoints.load(out, run.identity(), how.code, how.allow_code_change, how.notify)
        learner.load_state(ck["learner"])
        tr.load_state(ck.get("source", {}))
        return _State(learner, engines.Engine.from_dict(ck["engine"]), int(ck["step"]),
                      [list(r) for r in ck["curve"]])
    return _State(learner, engines.choose(run.train, len(run.spec.seeds)), 0, [])


def _save(run: Run, st: _State, tr: Source, out: Path, code: dict | None) -> None:
    blob = {"identity": run.identity(), "engine": st.engine.as_dict(), "step": st.step,
            "learner": st.learner.state(), "curve": st.rows, "source": tr.state()}
    checkpoints.save(out, blob | ({} if code is None else {"code": code}))
    write_curve(st.rows, out / layout.CURVE)


def snapshot_path(out: Path, step: int) -> Path:
    """Where the policy after learning step ``step`` is kept (``train.snapshot_interval``)."""
    return Path(out) / "policies" / f"step-{step}.pt"


def _snapshot(run: Run, st: _State, tr: Source, out: Path) -> None:
    """The policy after this step, in the policy.pt format with its step (written atomically;
    a resumed run writes the same file again)."""
    save_policy(snapshot_path(out, st.step), run.spec, run.record(st.engine), st.learner.actor,
                st.learner.critic, tr.action_mean, tr.action_std, step=st.step)


def _loop(run: Run, st: _State, tr: Source, evaluator: CurveEvaluation, out: Path,
          progress: Callable[[int, float | None], None] | None, stop: StopRequest,
          code: dict | None) -> None:
    """Learning steps until ``run.train.steps``; a stop signal ends it at the next step with a
    checkpoint of that step (``Interrupted``)."""
    cfg, seeds, labels = run.train, run.spec.seeds, run.labels()
    step_fn = learner_entry(cfg.learner).load().stepper(st.engine, run.learner_settings)
    if hasattr(tr, "set_engine"):   # a source that learns too (online ML-DDPG's model)
        tr.set_engine(st.engine)
    while st.step < cfg.steps:
        tr.advance(st.learner, st.step)
        batch = tr.sample(st.learner.gens, cfg.batch_size)
        closs, aloss = step_fn(st.learner, batch, cfg, st.step + 1)
        st.step += 1
        _check_finite(seeds, st.step, critic=closs, actor=aloss)
        if cfg.snapshot_interval and st.step % cfg.snapshot_interval == 0:
            _snapshot(run, st, tr, out)
        if st.step % cfg.eval_interval == 0:
            evaluator.submit(st.step, st.learner.actor, st.learner.critic)
        signum = stop.signum   # read once: a signal between two reads would skip the checkpoint
        checkpoint = st.step % cfg.checkpoint_interval == 0 or st.step == cfg.steps \
            or signum is not None
        latest = None
        for at, summary in evaluator.results(wait=checkpoint):
            st.rows += [[at, s, *v] for s, v in zip(labels, summary.tolist())]
            latest = float(summary[:, 0].mean())
        if checkpoint:
            _save(run, st, tr, out, code)
        if signum is not None and st.step < cfg.steps:
            raise Interrupted(st.step, signum)
        if progress is not None:
            progress(1, latest)


def train(run: Run, tr: Source, evaluator: CurveEvaluation, out: str | Path,
          layer1: dict | None = None, resume: bool | Resume = False,
          progress: Callable[[int, float | None], None] | None = None,
          attach: Callable[[Learner], Learner] | None = None) -> Path:
    """Train K seeds for ``run.train.steps`` learning steps into the run folder ``out``.
    ``attach``: applied to the fresh learner before a checkpoint is loaded into it (layer-1
    mode auxiliary: ``learn.auxiliary.attach``). SIGINT and SIGTERM stop it at the next step,
    after a checkpoint (``Interrupted``)."""
    out, t0 = Path(out), time.perf_counter()
    how = resume if isinstance(resume, Resume) else Resume(resume=resume)
    st = _start(run, tr, out, layer1, how, attach)
    if progress is not None and st.step:
        last = [r[2] for r in st.rows if r[0] == st.rows[-1][0]] if st.rows else None
        progress(st.step, sum(last) / len(last) if last else None)
    setup_threads(st.engine.threads)
    try:
        with deferred_stop() as stop:
            _loop(run, st, tr, evaluator, out, progress, stop, how.code)
    finally:
        evaluator.close()
    record = run.record(st.engine)
    checkpoints.finish(out)
    tr.save(out)   # before run.json, which says the run folder is complete
    save_policy(out / layout.POLICY, run.spec, record, st.learner.actor, st.learner.critic,
                tr.action_mean, tr.action_std)
    write_run_json(out / layout.RUN, run.spec.as_dict() | record | {
        "status": "complete", "steps": st.step, "learner": run.train.learner,
        "mlddpg_version": mlddpg.__version__})
    write_timing(out / TIMING, {"wall_seconds_last_session": time.perf_counter() - t0,
                                "evaluations_last_session": {"in_trainer": getattr(evaluator, "here", None),
                                                             "in_worker": getattr(evaluator, "sent", None)}})
    return out
