"""ML-DDPG step (1): fit the model network with L_m (the paper's ML-DDPG section; docs/method.md#ml-ddpg).

L_m = || s_{t+1} - s_hat_{t+1} ||^2 + lambda_m (r_{t+1} - r_hat_{t+1})^2, averaged over the
mini-batch, with s_{t+1} = layer 1 of the current model applied to o_{t+1}. Whether the target
carries gradient is our choice (``target_gradient``, default stop-gradient).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

import mlddpg
from mlddpg.common.atomic import save_torch, write_text
from mlddpg.common.errors import ConfigError, DataError, TrainingDiverged, UserError
from mlddpg.common.schema import to_dict
from mlddpg.common.seeding import parse_seeds, torch_generator
from mlddpg.common.threads import setup_threads
from mlddpg.config.algorithms import OBJECTIVES
from mlddpg.config.params import NetworkConfig, PretrainConfig, PretrainDefaults
from mlddpg.data.erd import ERD
from mlddpg.data.replay import Batch, Transitions, uniform_indices
from mlddpg.learn.nets import Layer1, ModelNetwork, frozen_stats
from mlddpg.learn.objectives import EMAModelNetwork, Objective, build_head_model, ema_update, trainable
from mlddpg.learn.optim import Adam

MODEL_FORMAT = "mlddpg-model"


def model_loss(model: ModelNetwork, o, a, r, o2, reward_weight: float, target_gradient: bool,
               target_layer: torch.nn.Module | None = None):
    """Per-seed L_m (K,), and its state and reward terms (each (K,)); the target s_{t+1} is
    ``target_layer`` (o2), by default the model's own layer 1."""
    s_hat, r_hat = model(o, a)
    layer = model.state if target_layer is None else target_layer
    with frozen_stats(model), torch.set_grad_enabled(target_gradient and torch.is_grad_enabled()):
        target = layer(o2)
    state_term = (target - s_hat).square().sum(-1).mean(-1)
    reward_term = (r - r_hat).square().mean(-1)
    return state_term + reward_weight * reward_term, state_term, reward_term


def _predictive_loss(model: ModelNetwork, b: Batch, cfg: PretrainConfig):
    return model_loss(model, b.obs, b.action, b.reward, b.next_obs, cfg.reward_weight,
                      cfg.target_gradient)


PREDICTIVE = Objective(_predictive_loss, None)


def _self_predictive_loss(model: EMAModelNetwork, b: Batch, cfg: PretrainConfig):
    """|| s-bar_{t+1} - s_hat_{t+1} ||^2 + lambda_m (r_{t+1} - r_hat_{t+1})^2, s-bar the EMA copy
    of layer 1 under stop-gradient (rate ``pretrain.ema``): the paper's L_m (its ML-DDPG section)
    with the slowly moving target of latent self-prediction (SPR, Schwarzer et al. 2021; the
    "ZP" objective with an EMA target of Ni et al. 2024)."""
    return model_loss(model, b.obs, b.action, b.reward, b.next_obs, cfg.reward_weight, False,
                      target_layer=model.target)


SELF_PREDICTIVE = Objective(_self_predictive_loss, None, network=EMAModelNetwork,
                            after_step=lambda model, cfg: ema_update(model, cfg.ema))


def objective(name: str) -> Objective:
    """The objective registered as ``name`` (``config.algorithms.OBJECTIVES``)."""
    if name not in OBJECTIVES:
        raise ConfigError(f"unknown objective {name!r}; choose one of {', '.join(OBJECTIVES)}")
    return OBJECTIVES[name].load()


def build_model(k: int, obs_dim: int, act_dim: int, net: NetworkConfig,
                seeds: Sequence[int], name: str = "predictive") -> torch.nn.Module:
    """The pre-training network of objective ``name``: its layer 1 is what ML-DDPG copies."""
    gens = [torch_generator(s, "model-init") for s in seeds]
    obj = objective(name)
    if obj.head is None:
        model = obj.network(k, obs_dim, act_dim, net.hidden, gens, net.batch_norm, net.bn_momentum,
                            fixed=net.bn_placement == "fixed")
    else:
        model = build_head_model(obj, k, obs_dim, act_dim, net, gens)
    if obj.layer_output == "avg-l1":
        model.state.use_avg_l1()
    return model


def optimiser(model: torch.nn.Module, cfg: PretrainConfig) -> torch.optim.Adam:
    """Adam (alpha_m) on the model's trainable parameters (``learn.objectives.trainable``)."""
    return torch.optim.Adam(trainable(model), lr=cfg.lr)


def check_finite(loss: torch.Tensor, seeds: Sequence[int], step: int) -> None:
    """One TrainingDiverged line for the first seed whose model loss (K,) is not finite."""
    bad = ~torch.isfinite(loss.detach())
    if bad.any():
        k = int(torch.nonzero(bad)[0, 0])
        raise TrainingDiverged(f"pre-training loss is {loss[k].item()} for seed {seeds[k]} at "
                               f"pre-training step {step}; no model was written")


@dataclass
class PretrainResult:
    model: torch.nn.Module
    seeds: tuple[int, ...]
    curve: np.ndarray  # rows: step, seed, loss, state_term, reward_term
    held_out: dict | None = None  # the objective's loss on ERD episodes after the prefix


@torch.no_grad()
def held_out_loss(model: torch.nn.Module, whole: ERD, obs_type: str, size: int,
                  cfg: PretrainConfig, samples: int = 5000) -> dict:
    """The objective's loss per seed on the transitions of the ERD episodes after the training
    prefix (the prefix's tail when the ERD holds nothing beyond it), actions scaled with the
    prefix's statistics as in training."""
    held, rows_ = whole.held_out(size, samples)
    prefix = whole.prefix(size)
    rows = ERD({k: v[rows_] for k, v in whole.arrays.items()}, whole.meta)
    tr = Transitions.from_erd(rows, obs_type, scaling=(prefix.action_mean, prefix.action_std))
    k = model.state.linear.weight.shape[0]
    was = model.training
    model.eval()
    obj = objective(cfg.objective)
    rows = window_rows(tr, cfg) if obj.window else torch.arange(len(tr))
    loss = obj.loss(model, tr.batch(rows.expand(k, *rows.shape)), cfg)[0]
    model.train(was)
    return {"held_out": bool(held), "samples": int(rows_.stop - rows_.start), "loss": loss.tolist()}


def window_rows(tr: Transitions, cfg: PretrainConfig) -> torch.Tensor:
    """(W, H) rows of every window of ``cfg.horizon`` transitions inside one episode
    (``Transitions.windows``); one DataError line where there is none."""
    rows = tr.windows(cfg.horizon)
    if len(rows) == 0:
        raise DataError(f"no episode of these data holds pretrain.horizon = {cfg.horizon} "
                        "transitions")
    return rows


def sample(tr: Transitions, gens, cfg: PretrainConfig, windows: torch.Tensor | None = None
           ) -> torch.Tensor:
    """A mini-batch's rows per seed, seed k's from its own generator: (K, B) uniform, or
    (K, B, H) windows drawn uniformly from ``windows`` (``window_rows``, for a window objective)."""
    if windows is None:
        return tr.indices(gens, cfg.batch_size)
    return windows[uniform_indices(len(windows), gens, cfg.batch_size)]


def one_step_objective(name: str, why: str) -> Objective:
    """The objective ``name`` where only single transitions reach it (``why``: who batches
    them); a window objective is one UserError line (exit 2)."""
    obj = objective(name)
    if obj.window:
        raise UserError(f"objective {name} learns from windows of transitions; {why} (a one-step "
                        "objective)")
    return obj


def model_step(model: torch.nn.Module, opt, batch, cfg: PretrainConfig, obj: Objective
               ) -> torch.Tensor:
    """One Adam step (alpha_m) of ``obj``'s loss summed over seeds, then its ``after_step``;
    (K, 3) losses (total, state, reward) before the step.

    ``opt`` is ``torch.optim.Adam`` (`mlddpg pretrain`) or ``learn.optim.Adam``, whose step the
    engine compiles with this function as one graph (online ML-DDPG's model update,
    ``learn.online_learning``): the gradient then comes from ``torch.autograd.grad``.
    """
    loss, st, rt = obj.loss(model, batch, cfg)
    if isinstance(opt, Adam):
        opt.step(torch.autograd.grad(loss.sum(), opt.params))
    else:
        opt.zero_grad(set_to_none=True)
        loss.sum().backward()
        opt.step()
    if obj.after_step is not None:
        obj.after_step(model, cfg)
    return torch.stack((loss, st, rt), 1).detach()


def model_update(model: torch.nn.Module, opt, batch, cfg: PretrainConfig,
                 seeds: Sequence[int], step: int) -> torch.Tensor:
    """``model_step`` of ``cfg.objective`` (eager), its loss checked finite."""
    vals = model_step(model, opt, batch, cfg, objective(cfg.objective))
    check_finite(vals[:, 0], seeds, step)
    return vals


def fit(data: ERD, obs_type: str, seeds: Sequence[int], cfg: PretrainConfig, net: NetworkConfig,
        progress: Callable[[int], None] | None = None) -> PretrainResult:
    """M Adam steps (alpha_m) of ``cfg.objective`` on uniform mini-batches; each seed its own
    init and batches."""
    tr = Transitions.from_erd(data, obs_type)
    model = build_model(len(seeds), tr.obs.shape[1], tr.action.shape[1], net, seeds, cfg.objective)
    if net.data_stats:
        model.state.start_stats(tr.obs)
    model.train()
    opt = optimiser(model, cfg)
    gens = [torch_generator(s, "model-batches") for s in seeds]
    rows = []
    windows = window_rows(tr, cfg) if objective(cfg.objective).window else None
    for step in range(1, cfg.steps + 1):
        vals = model_update(model, opt, tr.batch(sample(tr, gens, cfg, windows)), cfg, seeds, step)
        if step % cfg.log_interval == 0 or step == 1:
            rows += [(step, s, *v) for s, v in zip(seeds, vals.numpy())]
        if progress is not None:
            progress(1)
    return PretrainResult(model, tuple(seeds), np.array(rows, dtype=np.float64))


def save(result: PretrainResult, path: str | Path, *, obs_type: str, data: ERD, net: NetworkConfig,
         cfg: PretrainConfig, data_path: str) -> Path:
    """The model (all seeds) as .pt and its loss curve as <stem>.loss.csv, both atomic."""
    path = Path(path)
    blob = {
        "format": MODEL_FORMAT, "mlddpg_version": mlddpg.__version__,
        "state_dict": result.model.state_dict(), "seeds": list(result.seeds),
        "obs_type": obs_type, "obs_dim": int(data.obs(obs_type)[0].shape[1]),
        "action_dim": data.meta["action_dim"], "env": data.meta["env"],
        "network": to_dict(net), "pretrain": to_dict(cfg), "objective": cfg.objective,
        "held_out": result.held_out,
        "erd": {"path": data_path, "size": data.size, "seed": data.meta["seed"]},
    }
    save_torch(blob, path)
    lines = ["step,seed,loss,state_loss,reward_loss"]
    lines += [f"{int(s)},{int(k)},{v:.8g},{w:.8g},{x:.8g}" for s, k, v, w, x in result.curve]
    write_text(loss_curve_path(path), "\n".join(lines) + "\n")
    return path


def fit_and_save(whole: ERD, d: PretrainDefaults, cfg: PretrainConfig, net: NetworkConfig,
                 path: str | Path, data_path: str,
                 progress: Callable[[int], None] | None = None) -> PretrainResult:
    """`mlddpg pretrain`: fit on the prefix of ``d.size`` transitions of ``whole`` with seeds
    ``d.seeds``, measure the held-out loss (``ERD.held_out``), save model and loss curve."""
    setup_threads(cfg.threads)
    data = whole.prefix(d.size)
    result = fit(data, d.obs, parse_seeds(d.seeds), cfg, net, progress=progress)
    result.held_out = held_out_loss(result.model, whole, d.obs, d.size, cfg)
    save(result, path, obs_type=d.obs, data=data, net=net, cfg=cfg, data_path=data_path)
    return result


def loss_curve_path(model_path: str | Path) -> Path:
    p = Path(model_path)
    return p.with_name(p.stem + ".loss.csv")


def load(path: str | Path) -> dict:
    """Load a saved model file; one DataError line for anything wrong with it."""
    p = Path(path)
    if not p.is_file():
        raise DataError(f"{p}: model file not found (run `mlddpg pretrain` first)")
    try:
        blob = torch.load(p, map_location="cpu", weights_only=True)
    except Exception as exc:  # torch raises many kinds for truncated/foreign files
        raise DataError(f"{p}: unreadable model file: {str(exc).splitlines()[0][:200]}") from None
    if not isinstance(blob, dict) or blob.get("format") != MODEL_FORMAT:
        raise DataError(f"{p}: not an mlddpg model file")
    return blob


def model_objective(blob: dict) -> str:
    """The objective a loaded model file was pre-trained with (files before objectives: the
    paper's L_m)."""
    return blob.get("objective", "predictive")


def layer1_weights(blob: dict, seeds: Sequence[int], net: NetworkConfig,
                source: str = "model") -> dict[str, torch.Tensor]:
    """Layer-1 state dict (weights, bias and batch norm) of the given seeds from a model file."""
    return {k[len("state."):]: v for k, v in seed_state(blob, seeds, net, source).items()
            if k.startswith("state.")}


def seed_state(blob: dict, seeds: Sequence[int], net: NetworkConfig,
               source: str = "model") -> dict[str, torch.Tensor]:
    """The whole model's state dict of the given seeds from a model file (copies); a seed it
    lacks or another network is one DataError line."""
    have = list(blob["seeds"])
    missing = [s for s in seeds if s not in have]
    if missing:
        raise DataError(f"{source}: has no pre-trained model for seed {missing[0]} (has {have})")
    if to_dict(net) != blob["network"]:
        raise DataError(f"{source}: was trained with network {blob['network']}, not {to_dict(net)}")
    idx = torch.tensor([have.index(s) for s in seeds])
    return {k: v.index_select(0, idx) for k, v in blob["state_dict"].items()}


def random_layer1_weights(data: ERD, obs_type: str, seeds: Sequence[int],
                       net: NetworkConfig) -> dict[str, torch.Tensor]:
    """The control "ML-DDPG with a random frozen layer 1": a freshly initialised layer (stream
    "random-state-layer", not the model's) whose batch-norm statistics are the ERD prefix's
    own input mean and variance, so it differs from ML-DDPG's layer only in not being trained."""
    obs = torch.as_tensor(np.asarray(data.obs(obs_type)[0], dtype=np.float32))
    gens = [torch_generator(s, "random-state-layer") for s in seeds]
    layer = Layer1(len(seeds), obs.shape[1], net.hidden, gens, net.batch_norm, net.bn_momentum,
                       fixed=net.bn_placement == "fixed")
    layer.start_stats(obs)
    return layer.state_dict()
