"""`mlddpg fqe RUN`: fitted Q evaluation (``evaluate.fqe``) of a run's policies, its snapshots
(policies/step-<n>.pt) and its final policy, on the data it learned from or on ``--data``;
where the plant can run, checked against the truth on the same quantity
(``evaluate.fqe_truth``). It writes fqe.json (format ``mlddpg-fqe``, version 1).

Every number in fqe.json is a discounted value (sum_t gamma^t r_t from an episode start),
never the undiscounted return of the learning curve; undefined figures are null.
"""

from __future__ import annotations

import contextlib
import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from mlddpg.common.atomic import write_text
from mlddpg.common.errors import DataError, UserError
from mlddpg.common.schema import to_dict
from mlddpg.common.threads import setup_threads
from mlddpg.config.params import FQEConfig, Params
from mlddpg.data import erd as erd_mod
from mlddpg.data.replay import Transitions
from mlddpg.envs.make import plant_differences, with_plant
from mlddpg.evaluate import fqe
from mlddpg.evaluate.fqe_format import FQE_FORMAT, FQE_VERSION
from mlddpg.evaluate.fqe_truth import horizon, true_values
from mlddpg.learn.engine import COMPILE_FROM_STEPS, Engine
from mlddpg.learn.policy_file import PolicyFile, load_policy
from mlddpg.runs import layout
from mlddpg.runs.spec import read_run_json

ESTIMATE = ("discounted value of the data's episode starts: J = mean over episode starts s of "
            "Q(o_s, pi(o_s)), Q fitted to r + gamma (1 - terminal) Q'(o', pi(o'))")


@dataclass(frozen=True)
class Candidate:
    """One policy of the run: a snapshot or the final policy."""

    name: str            # "step-<n>" or "final"
    step: int
    file: PolicyFile


def _step_of(path: Path) -> int:
    tail = path.stem.removeprefix("step-")
    if not tail.isdigit():
        raise UserError(f"{path}: a snapshot's name is step-<learning step>.pt")
    return int(tail)


def _widths(f: PolicyFile) -> dict:
    return {n: tuple(t.shape) for n, t in f.actor.state_dict().items()}


def candidates(run_dir: Path) -> list[Candidate]:
    """The run's snapshots by step, then its final policy where no snapshot is of its step;
    every one of the same widths, seeds and observation type (one batch)."""
    snaps = sorted(run_dir.glob("policies/step-*.pt"), key=_step_of)
    out = [Candidate(p.stem, _step_of(p), load_policy(run_dir, p)) for p in snaps]
    if (run_dir / layout.POLICY).is_file():
        f = load_policy(run_dir)
        if not out or out[-1].step != int(f.train["steps"]):
            out.append(Candidate("final", int(f.train["steps"]), f))
    if not out:
        raise UserError(f"{run_dir}: no snapshots (policies/step-*.pt) and no final policy "
                        "(policy.pt); train with --snapshot-interval N, or finish the run")
    first = out[0]
    for c in out[1:]:
        if _widths(c.file) != _widths(first.file):
            raise UserError(f"{run_dir}: policy {c.name} has other widths than {first.name} "
                            f"({_widths(c.file)['state.linear.weight']} vs "
                            f"{_widths(first.file)['state.linear.weight']} in layer 1)")
        if (c.file.seeds, c.file.spec.obs_type) != (first.file.seeds, first.file.spec.obs_type):
            raise UserError(f"{run_dir}: policy {c.name} is of other seeds or observations than "
                            f"{first.name}")
    return out


@dataclass(frozen=True)
class DataGroup:
    """Data that some of the run's seeds are judged on (an online run: each seed its own)."""

    rows: list[int]          # indices into the run's seeds
    path: str
    erd: erd_mod.ERD


def _load(path: Path, size: int | None = None) -> erd_mod.ERD:
    if not path.is_file():
        raise DataError(f"{path}: no such ERD (pass the data with --data)")
    whole = erd_mod.load(path)
    return whole if size is None or size >= whole.size else whole.prefix(size)


def data_groups(run_dir: Path, f: PolicyFile, data: Path | None) -> list[DataGroup]:
    """``data`` for every seed; else the run's own: an online run's RUN/data-s<k>.npz, a
    replay's files per seed, an offline run's ERD prefix."""
    seeds, spec = f.seeds, f.spec
    if data is not None:
        return [DataGroup(list(range(len(seeds))), str(data), _load(data))]
    info = read_run_json(run_dir / layout.RUN) if (run_dir / layout.RUN).is_file() else {}
    online = "online" in info and "replay_of" not in info["online"]
    template = str(run_dir / "data-s{seed}.npz") if online else spec.data
    if "{seed}" in template:
        return [DataGroup([k], template.format(seed=s), _load(Path(template.format(seed=s))))
                for k, s in enumerate(seeds)]
    return [DataGroup(list(range(len(seeds))), template, _load(Path(template), spec.size))]


def check_data(g: DataGroup, f: PolicyFile, params: Params) -> None:
    """The data must come from the run's plant and give the policy's observation width."""
    env = g.erd.meta["env"]
    if env != f.spec.env:
        raise UserError(f"{g.path} holds data of {env}; the run learned on {f.spec.env}")
    diff = plant_differences(with_plant(params, env, f.plant), env, g.erd.meta["env_params"])
    if diff:
        raise UserError(f"{g.path} was collected on another plant than the run's: " + "; ".join(diff))
    width = g.erd.obs(f.spec.obs_type)[0].shape[1]
    obs_dim = f.actor.state.linear.weight.shape[1]
    if width != obs_dim:
        raise UserError(f"{g.path} gives {f.spec.obs_type} observations of width {width}; the "
                        f"policies take {obs_dim}")


def estimate_group(cands: list[Candidate], g: DataGroup, cfg: FQEConfig, gamma: float,
                   engine: Engine, progress=None) -> tuple[np.ndarray, np.ndarray, int, dict]:
    """(values (policies, seeds of g), the last loss per member, episodes, the fit's
    ``fqe.convergence``) on group ``g``, the run's action scaling applied to the data's actions."""
    first = cands[0].file
    tr = Transitions.from_erd(g.erd, first.spec.obs_type, (first.action_mean, first.action_std))
    policy = fqe.stack_actors([c.file.actor for c in cands], g.rows)
    seeds = [first.seeds[k] for k in g.rows]
    members = fqe.members_of(len(cands), seeds)
    starts = torch.as_tensor(fqe.episode_starts(g.erd.arrays["episode"]))
    st, losses = fqe.fit(tr, policy, members, cfg, gamma, engine, progress, tr.obs[starts])
    values = fqe.start_values(st, policy, tr.obs[starts])
    last = losses[-1] if len(losses) else np.full(len(members), np.nan)
    return values, last, len(starts), fqe.convergence(st.trace, fqe.convergence_window(cfg), cfg.steps)


def _truth(cands: list[Candidate], params: Params, cfg: FQEConfig, gamma: float) -> np.ndarray | None:
    """(policies, seeds, episodes) of true discounted returns, None where the plant cannot run.
    Every policy of seed s meets seed s's starts (one batch of policies x seeds)."""
    f = cands[0].file
    if cfg.truth_episodes == 0 or str(f.plant.get("id", "")).startswith("minari:"):
        return None
    run_params = with_plant(params, f.spec.env, f.plant)
    policy = fqe.stack_actors([c.file.actor for c in cands])
    v = true_values(f.spec.env, run_params, f.spec.obs_type, policy, f.seeds * len(cands),
                    f.action_mean, f.action_std, cfg.truth_episodes, gamma)
    return v.reshape(len(cands), len(f.seeds), cfg.truth_episodes)


def _null(x):
    """JSON numbers with null for NaN (and for None), recursively."""
    if isinstance(x, dict):
        return {k: _null(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_null(v) for v in x]
    if isinstance(x, float | np.floating):
        return None if not math.isfinite(float(x)) else float(x)
    return x


def _policies_json(cands, seeds, values, lows, highs, truth, loss) -> list[dict]:
    out = []
    for i, c in enumerate(cands):
        rows = [{"seed": s, "value": values[i, k], "ci_low": lows[i, k], "ci_high": highs[i, k],
                 "final_loss": loss[i, k],
                 "truth": None if truth is None else float(truth[i, k].mean())}
                for k, s in enumerate(seeds)]
        out.append({"name": c.name, "step": c.step, "seeds": rows,
                    "value_mean": float(values[i].mean()),
                    "truth_mean": None if truth is None else float(truth[i].mean())})
    return out


@contextlib.contextmanager
def _no_bar(what: str, total: int):
    yield None


def _fit_all(cands, groups, cfg: FQEConfig, gamma: float, progress) -> tuple[dict, list[int], list[dict]]:
    """Every group's fit; (policies, seeds) arrays of value, interval and last loss, the
    episodes and the convergence of each group."""
    p, k = len(cands), len(cands[0].file.seeds)
    arr = {n: np.full((p, k), np.nan) for n in ("value", "ci_low", "ci_high", "loss")}
    engine, episodes, conv = Engine(cfg.steps >= COMPILE_FROM_STEPS, cfg.threads), [], []
    for g in groups:
        values, loss, n, c = estimate_group(cands, g, cfg, gamma, engine, progress)
        conv.append(c)
        est = fqe.estimate(values, cfg.seed, cfg.bootstrap_samples)
        for name in ("value", "ci_low", "ci_high"):
            arr[name][:, g.rows] = np.asarray(est[name]).reshape(p, len(g.rows))
        arr["loss"][:, g.rows] = np.asarray(loss).reshape(p, len(g.rows))
        episodes.append(n)
    return arr, episodes, conv


def fqe_run(run_dir: str | Path, params: Params, cfg: FQEConfig, data: Path | None = None,
            out: str | Path | None = None, bar=None) -> dict:
    """Fit, estimate and (where the plant runs) check every policy of ``run_dir``; write
    ``out``/fqe.json (default the run folder) and return its content. ``bar(description,
    total)``: a context manager yielding ``advance(n)``, called after every regression step."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise UserError(f"{run_dir}: no such run folder")
    setup_threads(cfg.threads)
    cands = candidates(run_dir)
    f = cands[0].file
    groups = data_groups(run_dir, f, data)
    for g in groups:
        check_data(g, f, params)
    gamma = float(f.train["gamma"])
    what = f"FQE {len(cands)} policies x {len(f.seeds)} seeds"
    with (bar or _no_bar)(what, cfg.steps * len(groups)) as advance:
        arr, episodes, conv = _fit_all(cands, groups, cfg, gamma, advance)
    truth = _truth(cands, params, cfg, gamma)
    comparison = None if truth is None else fqe.compare(arr["value"].ravel(), truth.mean(-1).ravel(),
                                                        cfg.seed, cfg.bootstrap_samples)
    doc = {"format": FQE_FORMAT, "version": FQE_VERSION, "run": str(run_dir), "env": f.spec.env,
           "obs_type": f.spec.obs_type, "algo": f.spec.algo, "seeds": f.seeds, "gamma": gamma,
           "estimate": ESTIMATE, "discounted": True,
           "data": [{"path": g.path, "seeds": [f.seeds[k] for k in g.rows], "transitions": g.erd.size,
                     "episode_starts": n, "convergence": c}
                    for g, n, c in zip(groups, episodes, conv)],
           "converged": all(c["converged"] for c in conv),
           "interval": f"percentile bootstrap over episodes, {cfg.bootstrap_samples} samples, 95%",
           "fqe": to_dict(cfg),
           "policies": _policies_json(cands, f.seeds, arr["value"], arr["ci_low"], arr["ci_high"],
                                      truth, arr["loss"]),
           "truth": None if truth is None else {
               "episodes": cfg.truth_episodes, "what": "mean discounted return of greedy rollouts "
               "from the plant's training reset (on the arm its training reference rule), past "
               "the time limit", "min_steps": horizon(gamma)},
           "comparison": comparison}
    doc = _null(doc)
    write_text(Path(out or run_dir) / layout.FQE, json.dumps(doc, indent=2) + "\n")
    return doc
