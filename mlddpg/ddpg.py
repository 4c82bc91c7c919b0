"""DDPG and ML-DDPG: one training loop (PAPER.md sections 2-3).

ML-DDPG is this loop after copying the pre-trained model's layer 1 (weights, bias and batch
norm) into layer 1 of actor and critic and freezing it. One learning step = one critic update
and one actor update on one uniform mini-batch, then soft target updates.
"""

from __future__ import annotations

import copy
import json
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import torch

import mlddpg
from mlddpg.atomic import save_torch, write_text
from mlddpg.config import NetworkConfig, Params, TrainConfig, to_dict
from mlddpg.errors import DataError, TrainingDiverged
from mlddpg.evaluate import CURVE_COLUMNS, POLICY_FORMAT, CurveEvaluator
from mlddpg.nets import Actor, Critic, frozen_stats
from mlddpg.replay import Transitions
from mlddpg.seeding import torch_generator

CHECKPOINT_FORMAT = "mlddpg-checkpoint"


def saturation_penalty(a: torch.Tensor, bound: float) -> torch.Tensor:
    """sum_j (max(a_j - bound, 0) + max(-a_j - bound, 0))^2 (PAPER.md section 2), per sample."""
    return (torch.relu(a - bound) + torch.relu(-a - bound)).square().sum(-1)


def critic_loss(critic: Critic, critic_target: Critic, actor_target: Actor, batch, gamma: float,
                l2: float) -> torch.Tensor:
    """Per seed (K,): mean_B (r + gamma Q'(o', pi'(o')) - Q(o, a))^2 + (lambda_c / 2) sum ||W||^2.

    PAPER.md section 2; the bootstrap is cut only where the episode terminated.
    """
    o, a, r, o2, terminal = batch
    with torch.no_grad():
        y = r + gamma * (1.0 - terminal) * critic_target(o2, actor_target(o2))
    td = (y - critic(o, a)).square().mean(-1)
    return td + 0.5 * l2 * sum(w.square().sum((1, 2)) for w in critic.weights())


def actor_loss(actor: Actor, critic: Critic, o: torch.Tensor, weight: float,
               bound: float) -> torch.Tensor:
    """Per seed (K,): mean_B [-Q(o, pi(o)) + lambda_a * saturation_penalty(pi(o))]."""
    pi = actor(o)
    with frozen_stats(critic):
        q = critic(o, pi)
    return (-q + weight * saturation_penalty(pi, bound)).mean(-1)


@torch.no_grad()
def soft_update(target: torch.nn.Module, online: torch.nn.Module, tau: float) -> None:
    """w- <- (1 - tau) w- + tau w for every parameter and batch-norm statistic."""
    t = list(target.parameters()) + list(target.buffers())
    o = list(online.parameters()) + list(online.buffers())
    torch._foreach_lerp_(t, o, tau)


@dataclass
class Learner:
    """Actor, critic, their targets and optimisers for K seeds, plus the batch streams."""

    seeds: tuple[int, ...]
    actor: Actor
    critic: Critic
    actor_target: Actor
    critic_target: Critic
    actor_opt: torch.optim.Adam
    critic_opt: torch.optim.Adam
    gens: list[torch.Generator] = field(default_factory=list)
    engine: object | None = None   # fused.FusedEngine, or None for the autograd update

    def modules(self) -> dict[str, torch.nn.Module]:
        return {"actor": self.actor, "critic": self.critic, "actor_target": self.actor_target,
                "critic_target": self.critic_target}

    def state(self) -> dict:
        out = {k: m.state_dict() for k, m in self.modules().items()}
        out |= {"actor_opt": self.actor_opt.state_dict(), "critic_opt": self.critic_opt.state_dict(),
                "gens": [g.get_state() for g in self.gens]}
        if self.engine is not None:
            out["engine"] = self.engine.state()
        return out

    def load_state(self, state: dict) -> None:
        for k, m in self.modules().items():
            m.load_state_dict(state[k])
        self.actor_opt.load_state_dict(state["actor_opt"])
        self.critic_opt.load_state_dict(state["critic_opt"])
        for g, s in zip(self.gens, state["gens"]):
            g.set_state(s)
        if self.engine is not None:
            self.engine.load_state(state["engine"])


def make_learner(obs_dim: int, act_dim: int, seeds: Sequence[int], net: NetworkConfig,
                 cfg: TrainConfig, state_layer: dict | None = None) -> Learner:
    """Initialise per seed; with ``state_layer`` (ML-DDPG) copy it into both and freeze it.

    DDPG and ML-DDPG of the same seed share the initialisation of every other layer.
    """
    k = len(seeds)
    gens = [torch_generator(s, "agent-init") for s in seeds]
    args = (k, obs_dim, act_dim, net.hidden, gens, net.batch_norm, net.bn_momentum)
    actor, critic = Actor(*args), Critic(*args)
    if state_layer is not None:
        for m in (actor, critic):
            m.state.load_state_dict(state_layer)
            m.state.freeze()
    actor_target, critic_target = copy.deepcopy(actor).eval(), copy.deepcopy(critic).eval()
    for p in list(actor_target.parameters()) + list(critic_target.parameters()):
        p.requires_grad_(False)
    actor.train()
    critic.train()
    trainable = lambda m: [p for p in m.parameters() if p.requires_grad]  # noqa: E731
    lr = Learner(tuple(seeds), actor, critic, actor_target, critic_target,
                 torch.optim.Adam(trainable(actor), lr=cfg.actor_lr, fused=True),
                 torch.optim.Adam(trainable(critic), lr=cfg.critic_lr, fused=True),
                 [torch_generator(s, "train-batches") for s in seeds])
    if cfg.engine != "autograd":
        from mlddpg.fused import FusedEngine

        lr.engine = FusedEngine(lr, cfg, compile=cfg.engine == "compiled")
    return lr


def _apply(opt: torch.optim.Adam, loss: torch.Tensor) -> None:
    params = [p for g in opt.param_groups for p in g["params"]]
    for p, g in zip(params, torch.autograd.grad(loss.sum(), params)):
        p.grad = g
    opt.step()


def learning_step(lr: Learner, tr: Transitions, cfg: TrainConfig) -> tuple[torch.Tensor, torch.Tensor]:
    """One critic update, one actor update (with the updated critic), soft target updates."""
    batch = tr.batch(tr.indices(lr.gens, cfg.batch_size))
    if lr.engine is not None:
        return lr.engine.step(batch)
    closs = critic_loss(lr.critic, lr.critic_target, lr.actor_target, batch, cfg.gamma, cfg.critic_l2)
    _apply(lr.critic_opt, closs)
    aloss = actor_loss(lr.actor, lr.critic, batch[0], cfg.saturation_weight, cfg.saturation_bound)
    _apply(lr.actor_opt, aloss)
    soft_update(lr.actor_target, lr.actor, cfg.tau)
    soft_update(lr.critic_target, lr.critic, cfg.tau)
    return closs.detach(), aloss.detach()


def _check_finite(seeds, step: int, **losses: torch.Tensor) -> None:
    for name, v in losses.items():
        bad = ~torch.isfinite(v)
        if bad.any():
            seed = seeds[int(torch.nonzero(bad)[0, 0])]
            raise TrainingDiverged(f"{name} loss is {v[bad][0].item()} for seed {seed} at learning "
                                   f"step {step}; the last good checkpoint is kept")


@dataclass
class RunSpec:
    """Everything that defines a run (what a checkpoint must match to be resumed)."""

    env: str
    algo: str
    obs_type: str
    seeds: tuple[int, ...]
    data: str
    size: int
    model: str | None
    train: TrainConfig
    network: NetworkConfig

    def as_dict(self) -> dict:
        return {"env": self.env, "algo": self.algo, "obs_type": self.obs_type,
                "seeds": list(self.seeds), "data": self.data, "size": self.size,
                "model": self.model, "train": to_dict(self.train), "network": to_dict(self.network)}


def _resumable(spec: dict | None) -> dict | None:
    """What a checkpoint must match to be resumed: the spec without the fields that do not
    change the numbers (where the evaluations run)."""
    if spec is None:
        return None
    return spec | {"train": {k: v for k, v in spec["train"].items() if k != "eval_workers"}}


def write_curve(rows: list, path: Path) -> None:
    lines = ["step,seed," + ",".join(CURVE_COLUMNS)]
    lines += [f"{int(r[0])},{int(r[1])}," + ",".join(f"{v:.8g}" for v in r[2:]) for r in rows]
    write_text(path, "\n".join(lines) + "\n")


def train(spec: RunSpec, params: Params, tr: Transitions, out: str | Path,
          state_layer: dict | None = None, resume: bool = False,
          progress: Callable[[int, float | None], None] | None = None) -> Path:
    """Train K seeds for ``spec.train.steps`` learning steps; writes into the run folder:

    curve.csv (every eval_interval steps: step, seed, return, saturation share, final tip
    distance, mean Q along the rollout, realised discounted return), checkpoint.pt (every
    checkpoint_interval steps), policy.pt and run.json at the end.
    """
    cfg, out = spec.train, Path(out)
    if (spec.algo != "ddpg") != (state_layer is not None):
        raise ValueError("ML-DDPG needs a state layer and DDPG must not get one")
    lr = make_learner(tr.obs.shape[1], tr.action.shape[1], spec.seeds, spec.network, cfg, state_layer)
    ckpt_path, step, rows, t0 = out / "checkpoint.pt", 0, [], time.perf_counter()
    if resume and ckpt_path.exists():
        try:
            ck = torch.load(ckpt_path, map_location="cpu", weights_only=True)
        except Exception as exc:  # truncated or foreign file
            raise DataError(f"{ckpt_path}: unreadable checkpoint: {str(exc).splitlines()[0][:200]}") from None
        if not isinstance(ck, dict) or ck.get("format") != CHECKPOINT_FORMAT or \
                _resumable(ck.get("spec")) != _resumable(spec.as_dict()):
            raise DataError(f"{ckpt_path}: checkpoint belongs to a different run configuration")
        lr.load_state(ck["learner"])
        step, rows = int(ck["step"]), [list(r) for r in ck["curve"]]
        if progress is not None:
            progress(step, rows[-1][2] if rows else None)
    evaluator = CurveEvaluator(spec.env, params, spec.obs_type, spec.seeds, tr.action_mean,
                               tr.action_std, cfg.gamma, cfg.saturation_bound,
                               workers=cfg.eval_workers, threads=1)
    try:
        while step < cfg.steps:
            closs, aloss = learning_step(lr, tr, cfg)
            step += 1
            _check_finite(spec.seeds, step, critic=closs, actor=aloss)
            if step % cfg.eval_interval == 0:
                evaluator.submit(step, lr.actor, lr.critic)
            checkpoint = step % cfg.checkpoint_interval == 0 or step == cfg.steps
            latest = None
            for at, summary in evaluator.results(wait=checkpoint):
                rows += [[at, s, *v] for s, v in zip(spec.seeds, summary.tolist())]
                latest = float(summary[:, 0].mean())
            if checkpoint:
                save_torch({"format": CHECKPOINT_FORMAT, "spec": spec.as_dict(), "step": step,
                             "learner": lr.state(), "curve": rows}, ckpt_path)
                write_curve(rows, out / "curve.csv")
            if progress is not None:
                progress(1, latest)
    finally:
        evaluator.close()
    evaluations = {"in_trainer": evaluator.here, "in_worker": evaluator.sent}
    save_torch({"format": POLICY_FORMAT, "mlddpg_version": mlddpg.__version__,
                 "spec": spec.as_dict(), "actor": lr.actor.state_dict(),
                 "critic": lr.critic.state_dict(), "action_mean": tr.action_mean.tolist(),
                 "action_std": tr.action_std.tolist(), "env_params": to_dict(params.env(spec.env)),
                 "obs_dim": tr.obs.shape[1], "action_dim": tr.action.shape[1]}, out / "policy.pt")
    write_text(out / "run.json", json.dumps(spec.as_dict() | {
        "status": "complete", "steps": step, "wall_seconds_last_session": time.perf_counter() - t0,
        "evaluations_last_session": evaluations,
        "mlddpg_version": mlddpg.__version__}, indent=2) + "\n")
    return out
