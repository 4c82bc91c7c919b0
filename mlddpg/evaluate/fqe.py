"""Fitted Q evaluation (Le, Voloshin & Yue 2019): a policy's discounted value from fixed data,
without its simulator. Every (policy, seed) pair is one member of a batch axis, so 20 policies
of 5 seeds fit as one batch of 100 critics in one (compiled) step.

For member b with policy pi_b, Q_b is fitted by regression on the data's transitions,
  L_b = mean_B (r + gamma (1 - terminal) Q'_b(o', pi_b(o')) - Q_b(o, a))^2,
Q'_b a target copy refreshed every ``target_update`` steps; then
  J(pi_b) = mean over the data's episode starts s of Q_b(o_s, pi_b(o_s)),
the episode starts being each episode's real first step (from the ERD's episode index, never
the start of an arbitrary window). J is a *discounted* value of the start states, not the
undiscounted return of the learning curve. Actions are in the policy's scaled units (its
run's action mean and std), as the policy itself sees them.
"""

from __future__ import annotations

import copy
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import torch

from mlddpg.common.seeding import numpy_rng, torch_generator
from mlddpg.config.params import FQEConfig
from mlddpg.data.replay import Batch, Transitions
from mlddpg.learn.engine import Engine, wrap
from mlddpg.learn.nets import Actor, Critic
from mlddpg.learn.optim import Adam


def episode_starts(episode: np.ndarray) -> np.ndarray:
    """Indices of each episode's first transition: where the episode index changes (and 0)."""
    e = np.asarray(episode)
    if not len(e):
        return np.zeros(0, dtype=np.int64)
    return np.flatnonzero(np.r_[True, e[1:] != e[:-1]])


def stack_actors(actors: Sequence[Actor], rows: Sequence[int] | None = None) -> Actor:
    """One actor whose seed axis holds every (policy, seed) member, policy-major: member
    b = i * K + k is seed k (of ``rows``, default all) of policy i. Every actor must have the
    same shapes and options (a copy of the first, each parameter and statistic the members'
    concatenation)."""
    out = copy.deepcopy(actors[0])
    states = [a.state_dict() for a in actors]
    pick = slice(None) if rows is None else torch.as_tensor(list(rows), dtype=torch.long)
    for name, t in list(out.named_parameters()) + list(out.named_buffers()):
        t.data = torch.cat([s[name][pick] for s in states])
    for p in out.parameters():
        p.requires_grad_(False)
    return out.eval()


def fqe_loss(q: Critic, q_target: Critic, batch: Batch, next_action: torch.Tensor,
             gamma: float) -> torch.Tensor:
    """Per member (B,): mean_batch (r + gamma (1 - terminal) Q'(o', pi(o')) - Q(o, a))^2
    (fitted Q evaluation's regression; ``next_action`` = pi(o'), computed by the caller)."""
    with torch.no_grad():
        y = batch.reward + gamma * (1.0 - batch.terminal) * q_target(batch.next_obs, next_action)
    return (y - q(batch.obs, batch.action)).square().mean(-1)


@dataclass
class FQEState:
    q: Critic
    q_target: Critic
    opt: Adam
    gens: list[torch.Generator]
    trace: list = field(default_factory=list)  # (step, J (members,)): copies into Q' of the last two windows


CONVERGED = 0.05   # [ours] converged: no member's mean J moved more than 5% between the last two windows


def convergence_window(cfg: FQEConfig) -> int:
    """The regression steps of each of the two windows a fit's convergence compares: a tenth of
    the steps in whole copies into Q', at least one copy, and both windows within the fit."""
    w = max(cfg.target_update, cfg.steps // 10 // cfg.target_update * cfg.target_update)
    return max(1, min(w, cfg.steps // 2))


def convergence(trace: Sequence[tuple[int, np.ndarray]], window: int, steps: int) -> dict:
    """How much each member's J (the mean of its start values, read at every copy into Q') moved
    between the fit's last two windows: the mean over the last ``window`` steps minus the mean
    over the ``window`` before, relative to |J|; converged where no member's is above
    ``CONVERGED``. Means over windows, not two readings, so the regression's step-to-step noise
    does not read as drift."""
    after = [j for n, j in trace if n > steps - window]
    before = [j for n, j in trace if steps - 2 * window < n <= steps - window]
    if not after or not before:
        return {"window": int(window), "samples": [len(before), len(after)], "change": [],
                "max_relative_change": None, "threshold": CONVERGED, "converged": False}
    now, then = np.mean(after, axis=0), np.mean(before, axis=0)
    rel = np.abs(now - then) / np.maximum(np.abs(now), 1e-8)
    return {"window": int(window), "samples": [len(before), len(after)], "change": (now - then).tolist(),
            "max_relative_change": float(rel.max()), "threshold": CONVERGED,
            "converged": bool(rel.max() < CONVERGED)}


def fqe_step(st: FQEState, next_action: torch.Tensor, batch: Batch, gamma: float) -> torch.Tensor:
    """One regression step of every member on its mini-batch, given pi(o') for it: the loss, Adam."""
    loss = fqe_loss(st.q, st.q_target, batch, next_action, gamma)
    st.opt.step(torch.autograd.grad(loss.sum(), st.opt.params))
    return loss.detach()


TABLE_FLOATS = 1 << 26  # pi(o') of every row is kept while members x rows x p fits (256 MB)


@torch.no_grad()
def next_action_table(policy: Actor, next_obs: torch.Tensor, members: int,
                      chunk: int = 2048) -> torch.Tensor | None:
    """(members, N, p): pi_b(o'_i) of every member b for every row i, computed once (the policy
    is fixed while Q is fitted, so every step would recompute the same values), in chunks of
    rows; None where it would exceed ``TABLE_FLOATS``."""
    p = policy.out.weight.shape[2]
    if members * len(next_obs) * p > TABLE_FLOATS:
        return None
    return torch.cat([policy(next_obs[i:i + chunk].expand(members, -1, -1))
                      for i in range(0, len(next_obs), chunk)], dim=1)


@torch.no_grad()
def next_actions(table: torch.Tensor | None, policy: Actor, idx: torch.Tensor,
                 batch: Batch) -> torch.Tensor:
    """pi(o') of a mini-batch: looked up in ``table`` at rows ``idx`` (K, B), or computed."""
    if table is None:
        return policy(batch.next_obs)
    return torch.gather(table, 1, idx.unsqueeze(-1).expand(-1, -1, table.shape[2]))


def start_state(obs_dim: int, act_dim: int, members: Sequence[tuple[int, int]], cfg: FQEConfig,
                obs: torch.Tensor) -> FQEState:
    """Q and Q' for each member (policy index, seed): its own init and batch streams; batch
    norm on Q's input with the data's statistics (fixed, so Q and Q' see the same input)."""
    gens = [torch_generator(s, f"fqe-init/{i}") for i, s in members]
    q = Critic(len(members), obs_dim, act_dim, cfg.hidden, gens, True, 0.01, placement="fixed")
    q.state.start_stats(obs)
    target = copy.deepcopy(q)
    for p in target.parameters():
        p.requires_grad_(False)
    q.train()
    return FQEState(q, target.eval(), Adam([p for p in q.parameters() if p.requires_grad], cfg.lr),
                    [torch_generator(s, f"fqe-batches/{i}") for i, s in members])


def fit(tr: Transitions, policy: Actor, members: Sequence[tuple[int, int]], cfg: FQEConfig,
        gamma: float, engine: Engine, progress=None,
        start_obs: torch.Tensor | None = None) -> tuple[FQEState, np.ndarray]:
    """``cfg.steps`` regression steps of every member at once (discount ``gamma``, the run's);
    the loss (members,) at every copy into Q', stacked (copies, members). With ``start_obs``
    J per member is read at every copy into Q' of the last two ``convergence_window``s (and at
    each window's end) and kept in ``st.trace`` (reading it changes nothing the fit computes)."""
    st = start_state(tr.obs.shape[1], tr.action_dim(), members, cfg, tr.obs)
    step = wrap(engine, sys.modules[__name__], "fqe_step")
    table = next_action_table(policy, tr.next_obs, len(members))
    watch = None
    if start_obs is not None:
        w = convergence_window(cfg)

        def watch(n: int, copied: bool) -> None:
            if n > cfg.steps - 2 * w and (copied or n in (cfg.steps - w, cfg.steps)):
                st.trace.append((n, start_values(st, policy, start_obs).mean(-1)))
                st.q.train()
    losses = regress(st, step, policy, table, tr, cfg, gamma, range(1, cfg.steps + 1), progress, watch)
    return st, np.array(losses)


def regress(st: FQEState, step, policy: Actor, table: torch.Tensor | None, tr: Transitions,
            cfg: FQEConfig, gamma: float, numbers: range, progress=None, watch=None) -> list[np.ndarray]:
    """Regression steps ``numbers`` (1-based) of every member with ``step`` (``fqe_step`` under
    an engine): each member's own mini-batch, pi(o') from ``table``, Q copied into Q' every
    ``cfg.target_update`` steps; ``watch(n, copied)`` after each step; the losses (members,) at
    the copies."""
    losses = []
    for n in numbers:
        idx = tr.indices(st.gens, cfg.batch)
        batch = tr.batch(idx)
        loss = step(st, next_actions(table, policy, idx, batch), batch, gamma)
        copied = n % cfg.target_update == 0
        if copied:
            st.q_target.load_state_dict(st.q.state_dict())
            losses.append(loss.numpy())
        if watch is not None:
            watch(n, copied)
        if progress is not None:
            progress(1)
    return losses


@torch.no_grad()
def start_values(st: FQEState, policy: Actor, start_obs: torch.Tensor) -> np.ndarray:
    """(members, starts): Q_b(o_s, pi_b(o_s)) at every episode start."""
    o = start_obs.expand(len(st.gens), -1, -1)
    st.q.eval()
    return st.q(o, policy(o)).numpy().astype(np.float64)


def estimate(values: np.ndarray, seed: int, samples: int = 2000, level: float = 0.95) -> dict:
    """J per member (the mean over episode starts) and its percentile bootstrap interval over
    episodes (the same resampled episodes for every member, so members compare)."""
    v = np.asarray(values)
    idx = numpy_rng(seed, "fqe-bootstrap").integers(0, v.shape[1], size=(samples, v.shape[1]))
    boot = v[:, idx].mean(-1)
    a = (1 - level) / 2
    lo, hi = np.quantile(boot, [a, 1 - a], axis=1)
    return {"value": v.mean(1).tolist(), "ci_low": lo.tolist(), "ci_high": hi.tolist(),
            "episodes": int(v.shape[1]), "samples": samples, "method": "percentile bootstrap over episodes"}


def members_of(n_policies: int, seeds: Sequence[int]) -> list[tuple[int, int]]:
    """(policy index, seed) of every member, policy-major (as ``stack_actors`` stacks)."""
    return [(i, s) for i in range(n_policies) for s in seeds]


def _ranks(x: np.ndarray) -> np.ndarray:
    """Ranks with ties given their average rank."""
    r = np.empty(len(x))
    r[np.argsort(x, kind="mergesort")] = np.arange(len(x))
    _, inv, counts = np.unique(x, return_inverse=True, return_counts=True)
    return (np.bincount(inv, weights=r) / counts)[inv]


def _spearman(x: np.ndarray, y: np.ndarray) -> float:
    rx, ry = _ranks(x), _ranks(y)
    return float(np.corrcoef(rx, ry)[0, 1]) if np.std(rx) > 0 and np.std(ry) > 0 else float("nan")


def _scores(est: np.ndarray, truth: np.ndarray) -> tuple[float, float, float]:
    """Spearman rank correlation, regret@1 (the best true value minus that of FQE's pick) and
    mean absolute error of estimates against true values, over members."""
    return _spearman(est, truth), float(truth.max() - truth[np.argmax(est)]), \
        float(np.abs(est - truth).mean())


def compare(est: Sequence[float], truth: Sequence[float], seed: int, samples: int = 2000,
            level: float = 0.95) -> dict:
    """The three scores of ``_scores`` with percentile bootstrap intervals over members
    (policies x seeds resampled with replacement); a score that is undefined in a resample
    (e.g. a rank correlation of identical values) is left out of that resample, and a score
    that is undefined outright is None."""
    e, t = np.asarray(est, dtype=np.float64), np.asarray(truth, dtype=np.float64)
    rng = numpy_rng(seed, "fqe-compare")
    point = _scores(e, t)
    boot = np.array([_scores(e[i], t[i]) for i in rng.integers(0, len(e), size=(samples, len(e)))])
    a, out = (1 - level) / 2, {"members": int(len(e)), "samples": samples,
                               "method": "percentile bootstrap over members"}
    for j, name in enumerate(("spearman", "regret_at_1", "mean_abs_error")):
        col = boot[:, j][np.isfinite(boot[:, j])]
        ok = np.isfinite(point[j]) and len(col)
        lo, hi = (float(q) for q in np.quantile(col, [a, 1 - a])) if ok else (None, None)
        out[name] = {"value": float(point[j]) if ok else None, "ci_low": lo, "ci_high": hi}
    return out
