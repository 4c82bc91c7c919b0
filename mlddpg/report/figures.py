"""The report's figures as PNG: Fig. 3 (learning curves per setting, as the paper's figure of
the same numbers), the online runs' curves beside offline learning on their data, and
seed-mean curves side by side for the fidelity experiments (docs/results/fidelity.md).

matplotlib is imported only here and in ``mlddpg.evaluate.figures``.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from mlddpg.config.algorithms import label  # noqa: E402
from mlddpg.evaluate.figures import save_png  # noqa: E402
from mlddpg.runs.folders import RunData  # noqa: E402


def size_label(n: int) -> str:
    return f"{n / 1000:g}K"


def _band(ax, r: RunData, name: str, alpha: float = 0.25, **style) -> None:
    """One run's learning curve: the mean over seeds and a +- sample std band (none for one seed)."""
    ret, x = r.curve["return"], r.steps / 1000
    mean = ret.mean(0)
    std = ret.std(0, ddof=1) if len(ret) > 1 else 0.0 * mean
    line, = ax.plot(x, mean, label=name, **style)
    ax.fill_between(x, mean - std, mean + std, color=line.get_color(), alpha=alpha, lw=0)


def _finish(ax, title: str, ylabel: str | None, legend: int = 7) -> None:
    """A learning-curve panel's title, axis labels, grid and legend."""
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("learning steps [1000]")
    if ylabel:
        ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=legend)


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
            _finish(ax, f"{env}, o_{obs}, ERD {size_label(size)}", "evaluation return" if j == 0 else None)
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
        _finish(ax, f"{env}, o_{obs}, online", "evaluation return")
    fig.tight_layout()
    return save_png(fig, path)


def mean_curves(panels: dict[str, dict[str, tuple]], path: Path, columns: int = 2) -> Path:
    """Seed-mean learning curves side by side (the fidelity experiments): ``panels`` maps a
    panel's title to {line label: (steps, returns (seeds, evaluations))}."""
    rows = -(-len(panels) // columns)
    fig, axes = plt.subplots(rows, columns, figsize=(5.2 * columns, 3.4 * rows), squeeze=False)
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for ax, (title, lines) in zip(axes.flat, panels.items()):
        for i, (name, (steps, ret)) in enumerate(lines.items()):
            ax.plot(steps / 1000, ret.mean(0), label=f"{name} ({len(ret)} seeds)", lw=1.0,
                    color=f"C{i % 10}", ls="-" if i < 10 else "--")
        _finish(ax, title, "evaluation return (seed mean)", legend=6)
    fig.tight_layout()
    return save_png(fig, path)


def fqe_scatter(docs: list[dict], path: Path, columns: int = 3) -> Path:
    """One panel per `mlddpg fqe` result with a truth: each policy x seed's FQE estimate against
    its true discounted value (colour: the snapshot's learning step), and the identity line."""
    docs = [d for d in docs if d.get("truth")]
    rows = max(1, -(-len(docs) // columns))
    fig, axes = plt.subplots(rows, columns, figsize=(4 * columns, 3.6 * rows), squeeze=False)
    for ax, d in zip(axes.flat, docs):
        pts = [(s["truth"], s["value"], p["step"]) for p in d["policies"] for s in p["seeds"]
               if s["truth"] is not None and s["value"] is not None]
        t, v, step = zip(*pts)
        sc = ax.scatter(t, v, c=[s / 1000 for s in step], cmap="viridis", s=14)
        lo, hi = min(t + v), max(t + v)
        ax.plot([lo, hi], [lo, hi], color="grey", lw=0.8, ls="--")
        ax.set_title(Path(d["run"]).name, fontsize=9)
        ax.set_xlabel("true discounted value")
        ax.set_ylabel("FQE estimate")
        ax.grid(alpha=0.3)
        fig.colorbar(sc, ax=ax, label="snapshot [1000 steps]")
    for ax in list(axes.flat)[len(docs):]:
        ax.axis("off")
    fig.tight_layout()
    return save_png(fig, path)
