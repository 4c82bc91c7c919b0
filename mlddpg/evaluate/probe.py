"""What the learned layer 1 represents: linear probes of the internal state and the weight
it puts on o_unrelated's noise inputs (the paper's conclusion asks for this)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import torch


def r_squared(features: np.ndarray, target: np.ndarray, block: int = 50) -> np.ndarray:
    """Linear probe (the paper's conclusion, "what representation is learned"): least squares of
    ``target`` on [features, 1], fitted on alternate blocks of ``block`` consecutive rows and
    scored (R^2 per target column) on the blocks in between, so both halves span the same
    episodes and neighbouring, nearly equal rows rarely straddle the split."""
    fit = (np.arange(len(features)) // block) % 2 == 0
    x = np.hstack((features, np.ones((len(features), 1))))
    coef, *_ = np.linalg.lstsq(x[fit], target[fit], rcond=None)
    test = target[~fit]
    resid = test - x[~fit] @ coef
    total = ((test - test.mean(axis=0)) ** 2).sum(axis=0)
    return 1 - (resid ** 2).sum(axis=0) / np.maximum(total, 1e-300)


def input_weight_share(layer1, index: Sequence[int]) -> np.ndarray:
    """Per seed, the share of layer-1 weight magnitude on the inputs at ``index``, measured on
    the batch-normalised inputs (|gamma_i W_ij|), so input scale does not count."""
    w = layer1.linear.weight.detach().abs()
    if layer1.norm is not None:
        w = w * layer1.norm.weight.detach().abs().transpose(1, 2)
    w = w.sum(dim=2).numpy()  # (K, n_in)
    return w[:, list(index)].sum(axis=1) / w.sum(axis=1)


FEW = 64  # rows the few-sample probe fits on


def few_sample_r2(features: np.ndarray, target: np.ndarray, n: int = FEW,
                  ridge: float = 1e-3) -> np.ndarray:
    """R^2 of a ridge fit of ``target`` on [features, 1] from its first ``n`` rows only, scored
    on the rest: a compact representation of the state generalises from few samples, a wide
    random projection over-fits them."""
    x = np.hstack((features, np.ones((len(features), 1))))
    a = x[:n].T @ x[:n] + ridge * np.eye(x.shape[1])
    coef = np.linalg.solve(a, x[:n].T @ target[:n])
    test = target[n:]
    resid = test - x[n:] @ coef
    total = ((test - test.mean(axis=0)) ** 2).sum(axis=0)
    return 1 - (resid ** 2).sum(axis=0) / np.maximum(total, 1e-300)


RANK_TOLERANCES = (1e-3, 1e-2, 1e-1)  # of the largest singular value


def collapse(features: np.ndarray) -> dict:
    """Collapse probes of a (T, H) learned state (rows: samples): the effective rank at each of
    ``RANK_TOLERANCES`` (singular values of the feature matrix above tol times the largest;
    0 for an all-zero matrix) and the condition number (largest / smallest singular value,
    None where the smallest is 0). A layer whose units all carry the same signal has rank 1."""
    sv = np.linalg.svd(np.asarray(features, dtype=np.float64), compute_uv=False)
    top = sv[0] if len(sv) else 0.0
    ranks = {f"rank_{tol:g}": int((sv > tol * top).sum()) if top > 0 else 0 for tol in RANK_TOLERANCES}
    cond = float(top / sv[-1]) if top > 0 and sv[-1] > 0 else None
    return ranks | {"condition": cond}


def _collapse_probes(feats: np.ndarray) -> dict:
    """``collapse`` per seed of (K, T, H) features: per-seed lists and their means (the
    condition number's over the seeds where it is finite, None where none is)."""
    per = [collapse(f) for f in feats]
    out = {}
    for key in per[0]:
        vals = [p[key] for p in per]
        finite = [v for v in vals if v is not None]
        out[key] = float(np.mean(finite)) if finite else None
        out[f"{key}_per_seed"] = vals
    return out


def _rows(data, obs_type: str, size: int, samples: int):
    held_out, sl = data.held_out(size, samples)
    return held_out, data.obs(obs_type)[0][sl], data.arrays["state"][sl], \
        data.arrays["next_state"][sl], data.arrays["action"][sl]


def probe_run(policy, data, obs_type: str, size: int, samples: int, noise_index: Sequence[int]) -> dict:
    """Probes of each network's learned state on the ERD's held-out rows (``ERD.held_out``: the
    episodes after the run's training prefix, else the prefix's tail), per seed and averaged:

    - ``r2``: the internal state, linear (the paper's question what representation is learned);
    - ``next_r2``: the next internal state from [s, a], linear (a forward model's fit);
    - ``few_r2``: the internal state from only ``FEW`` samples (ridge), scored on the rest;
    - the collapse probes (``collapse``): effective ranks and the condition number;
    - for o_unrelated the share of layer-1 weight on the noise inputs.
    """
    held_out, obs, state, nxt, act = _rows(data, obs_type, size, samples)
    out: dict = {"held_out": bool(held_out), "samples": int(len(obs))}
    with torch.no_grad():
        x = torch.from_numpy(np.ascontiguousarray(obs, dtype=np.float32))
        x = x.unsqueeze(0).expand(len(policy.seeds), -1, -1)
        for name, net in (("actor", policy.actor), ("critic", policy.critic)):
            feats = net.state.eval()(x).numpy().astype(np.float64)
            per = [r_squared(f, state).mean() for f in feats]
            out[f"{name}_r2"] = float(np.mean(per))
            out[f"{name}_r2_per_seed"] = [float(v) for v in per]
            if name == "actor":
                out |= {"r2": out["actor_r2"], "r2_per_seed": out["actor_r2_per_seed"]}
                nxt_r2 = [r_squared(np.hstack((f, act)), nxt).mean() for f in feats]
                few = [few_sample_r2(f, state).mean() for f in feats]
                out |= {"next_r2": float(np.mean(nxt_r2)), "next_r2_per_seed": nxt_r2,
                        "few_r2": float(np.mean(few)), "few_r2_per_seed": few}
                out |= _collapse_probes(feats)
    if noise_index:
        share = input_weight_share(policy.actor.state, noise_index)
        out["noise_weight_share"] = float(share.mean())
        out["noise_weight_share_per_seed"] = share.tolist()
    return out


def pca_2d(features: np.ndarray) -> np.ndarray:
    """(T, H) -> (T, 2): the learned state along an episode on its first two principal axes."""
    x = features - features.mean(axis=0)
    _, _, vt = np.linalg.svd(x, full_matrices=False)
    return x @ vt[:2].T


def unit_state_correlation(features: np.ndarray, state: np.ndarray) -> np.ndarray:
    """(H, s) Pearson correlation of every layer-1 unit with every internal-state dimension
    (0 where a unit or a dimension is constant along the episode)."""
    f = features - features.mean(axis=0)
    z = state - state.mean(axis=0)
    norm = np.outer(np.linalg.norm(f, axis=0), np.linalg.norm(z, axis=0))
    return np.divide(f.T @ z, norm, out=np.zeros((f.shape[1], z.shape[1])), where=norm > 0)
