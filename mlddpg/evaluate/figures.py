"""The evaluation's figures as PNG: Fig. 4 (the tip against its reference, as the paper's
figure of the same numbers) and the learned state against the true state.

matplotlib is imported only here and in ``mlddpg.report.figures`` (recording.py is Rerun's);
``save_png`` writes both modules' figures.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from mlddpg.common.atomic import atomic_open  # noqa: E402
from mlddpg.evaluate.probe import pca_2d, unit_state_correlation  # noqa: E402


def save_png(fig, path: str | Path) -> Path:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, metadata={"Software": None})
    plt.close(fig)
    with atomic_open(path, "wb") as f:
        f.write(buf.getvalue())
    return Path(path)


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


def recording_series(groups: Sequence[tuple[str, object]], task, seeds: Sequence[int], bound: float,
                     title: str, path: str | Path) -> Path:
    """The time series of a recording as one PNG, for a reader without a display: a row per
    entity (``Rollout.time_series``: the plant's series, action, control, reward, learned
    state), a column per episode group (the octopus's generalisation test beside the
    evaluation), every seed's first episode overlaid (the learned state: the first seed's)."""
    per = [[roll.time_series(k, task, bound) for k in range(len(seeds))] for _, roll in groups]
    names = list(per[0][0])
    fig, axes = plt.subplots(len(names), len(groups), figsize=(7 * len(groups), 1.8 * len(names)),
                             sharex="col", squeeze=False)
    dt = task.control_dt
    for col, ((prefix, _), rows) in enumerate(zip(groups, per)):
        for row, name in enumerate(names):
            ax = axes[row, col]
            for k, (seed, series) in enumerate(zip(seeds, rows)):
                if name == "learned_state" and k > 0:
                    break
                labels, values, steps = series[name]
                for j, label in enumerate(labels):
                    ax.plot(steps * dt, values[:, j], lw=0.6 if name == "learned_state" else 0.9,
                            color=f"C{k}", ls=("-", "--", ":", "-.")[j % 4],
                            label=f"seed {seed} {label}" if len(labels) * len(seeds) <= 12 else None)
            ax.set_title(f"{prefix}{name}", fontsize=8, loc="left")
            ax.grid(alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=6, ncol=3, loc="upper right")
        axes[-1, col].set_xlabel("time [s]")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    return save_png(fig, path)
