"""Every figure, as PNG: the only module that imports matplotlib (recording.py is Rerun's).

Fig. 3 (learning curves per setting) and Fig. 4 (the tip against its reference) follow the
paper's figures of the same numbers.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from mlddpg.algos import label  # noqa: E402
from mlddpg.atomic import atomic_open  # noqa: E402
from mlddpg.probe import pca_2d, unit_state_correlation  # noqa: E402
from mlddpg.runs import RunData  # noqa: E402


def size_label(n: int) -> str:
    return f"{n / 1000:g}K"


def save_png(fig, path: str | Path) -> Path:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, metadata={"Software": None})
    plt.close(fig)
    with atomic_open(path, "wb") as f:
        f.write(buf.getvalue())
    return Path(path)


def _band(ax, r: RunData, name: str, alpha: float = 0.25, **style) -> None:
    """One run's learning curve: the mean over seeds and a +- std band."""
    ret, x = r.curve["return"], r.steps / 1000
    mean, std = ret.mean(0), ret.std(0)
    line, = ax.plot(x, mean, label=name, **style)
    ax.fill_between(x, mean - std, mean + std, color=line.get_color(), alpha=alpha, lw=0)


def fig3(runs: list[RunData], env: str, path: Path) -> Path:
    """Fig. 3: learning curves per setting, mean +- std over seeds, both algorithms."""
    runs = [r for r in runs if r.key[0] == env]
    obs_types = sorted({r.key[1] for r in runs}, reverse=True)
    sizes = sorted({r.key[2] for r in runs})
    fig, axes = plt.subplots(len(obs_types), len(sizes), figsize=(4.2 * len(sizes), 3.2 * len(obs_types)),
                             squeeze=False, sharey="row")
    for i, obs in enumerate(obs_types):
        for j, size in enumerate(sizes):
            ax = axes[i, j]
            for r in runs:
                if r.key[1:] == (obs, size):
                    _band(ax, r, f"{label(r.algo)} ({len(r.seeds)} seeds)")
            ax.set_title(f"{env}, o_{obs}, ERD {size_label(size)}", fontsize=9)
            ax.set_xlabel("learning steps [1000]")
            if j == 0:
                ax.set_ylabel("evaluation return")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.tight_layout()
    return save_png(fig, path)


def online_curves(runs: list[RunData], env: str, path: Path) -> Path:
    """Learning curves of online runs and of offline learning on their final data (`--replay`),
    one panel per observation type, mean +- std over seeds."""
    runs = [r for r in runs if r.key[0] == env]
    obs_types = sorted({r.key[1] for r in runs}, reverse=True)
    fig, axes = plt.subplots(1, len(obs_types), figsize=(5.2 * len(obs_types), 3.4), squeeze=False,
                             sharey="row")
    colours = {a: f"C{i}" for i, a in enumerate(sorted({r.algo for r in runs}))}
    for ax, obs in zip(axes[0], obs_types):
        for r in sorted((r for r in runs if r.key[1] == obs), key=lambda r: (r.mode, r.algo)):
            what = "online" if r.mode == "online" else "offline on the online data"
            _band(ax, r, f"{label(r.algo)} {what} ({len(r.seeds)} seeds, {r.spec.get('steps', 0) // 1000}K "
                  "steps)", 0.15, ls="-" if r.mode == "online" else "--", color=colours[r.algo])
        ax.set_title(f"{env}, o_{obs}, online", fontsize=9)
        ax.set_xlabel("learning steps [1000]")
        ax.set_ylabel("evaluation return")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    return save_png(fig, path)


def fig4(roll, task, seeds: Sequence[int], title: str, path: str | Path) -> Path:
    """Fig. 4: the tip's x coordinate against its reference (a plant without a tip: its first
    time series), and action 1, every seed's first evaluation episode."""
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    dt = task.control_dt
    for k, seed in enumerate(seeds):
        n = int(roll.valid[k].sum())
        series = task.series(roll.state[k, : n + 1])
        names, xs = series.get("tip/x") or next(iter(series.values()))
        t = np.arange(n + 1) * dt
        if k == 0 and "tip/x" in series:
            ax1.plot(t, xs[:, 1], "k--", lw=1.2, label="reference")
        ax1.plot(t, xs[:, 0], lw=1, alpha=0.8, label=f"seed {seed}")
        ax1.set_ylabel("tip x [m]" if "tip/x" in series else names[0])
        ax2.plot(np.arange(n) * dt, roll.control[k, :n, 0], lw=0.8, alpha=0.8, label=f"seed {seed}")
    ax2.set_ylabel("u_1 (applied)")
    ax2.set_xlabel("time [s]")
    ax1.set_title(title, fontsize=9)
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
    ax1.legend(fontsize=7, ncol=3)
    fig.tight_layout()
    return save_png(fig, path)


def representation(roll, task, seed: int, title: str, path: str | Path) -> Path:
    """The learned state of one seed's first evaluation episode against the true state: the
    unit x state-dimension correlation matrix, and its 2-D PCA projection along the episode
    coloured by the tip's x (a plant without a tip: its first time series)."""
    n = int(roll.valid[0].sum())
    feats, states = roll.features[0, :n].astype(np.float64), roll.state[0, :n]
    series = task.series(roll.state[0, : n + 1])
    names, xs = series.get("tip/x") or next(iter(series.values()))
    corr, xy = unit_state_correlation(feats, states), pca_2d(feats)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    im = ax1.imshow(corr, aspect="auto", cmap="RdBu_r", vmin=-1, vmax=1, interpolation="nearest")
    ax1.set_xlabel("internal state dimension")
    ax1.set_ylabel("layer-1 unit")
    fig.colorbar(im, ax=ax1, label="correlation")
    sc = ax2.scatter(xy[:, 0], xy[:, 1], c=xs[:n, 0], s=4, cmap="viridis")
    ax2.plot(xy[:, 0], xy[:, 1], lw=0.3, color="grey", alpha=0.5)
    ax2.set_xlabel("PC 1")
    ax2.set_ylabel("PC 2")
    fig.colorbar(sc, ax=ax2, label=f"tip x [m], seed {seed}" if "tip/x" in series else names[0])
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    return save_png(fig, path)
