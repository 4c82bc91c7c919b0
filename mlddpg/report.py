"""The report: Table II, the extra normalisations, the paired comparison, Figs. 3-4 and the probe.

PAPER.md section 6 defines the metrics (``mlddpg.metrics``), section 7 gives the paper's
Table II that every cell is printed beside, section 8 names the representation question that
the probe answers. Everything here reads finished runs (``curve.csv``, ``run.json``,
``policy.pt``) and writes ``report.md``, PNG figures and ``metrics.json``.
"""

from __future__ import annotations

import io
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from mlddpg.atomic import atomic_open, write_text  # noqa: E402
from mlddpg.config import Params, ReportConfig  # noqa: E402
from mlddpg.errors import DataError, UserError  # noqa: E402
from mlddpg.evaluate import CURVE_COLUMNS  # noqa: E402
from mlddpg.metrics import curve_metrics, final_window  # noqa: E402
from mlddpg.seeding import numpy_rng  # noqa: E402

PAIRED = ("ddpg", "mlddpg")  # the pair the paired comparison subtracts
ALGO_NAMES = {"ddpg": "DDPG", "mlddpg": "ML-DDPG", "mlddpg-random": "ML-DDPG, random layer 1"}

# PAPER.md section 7, Table II (2-link arm): (tau_rise [1000 steps], tau_s [1000 steps], R_f)
PAPER_TABLE2 = {
    ("arm2", "unrelated", 15000): {"ddpg": (3.0, 3.2, -0.22), "mlddpg": (2.0, 3.5, -0.18)},
    ("arm2", "unrelated", 30000): {"ddpg": (3.0, 8.6, -0.24), "mlddpg": (2.8, 3.8, -0.16)},
    ("arm2", "unrelated", 90000): {"ddpg": (3.4, 3.7, -0.19), "mlddpg": (1.9, 2.6, -0.13)},
    ("arm2", "redundant", 15000): {"ddpg": (2.5, 11.6, -0.26), "mlddpg": (3.7, 17.2, -0.28)},
    ("arm2", "redundant", 30000): {"ddpg": (4.8, 5.1, -0.21), "mlddpg": (1.9, 2.5, -0.18)},
    ("arm2", "redundant", 90000): {"ddpg": (5.9, 6.2, -0.19), "mlddpg": (11.3, 12.2, -0.15)},
}


# ----------------------------------------------------------------------------- runs

@dataclass
class RunData:
    """One finished run: its spec and its learning curve as (n_seeds, n_evals) arrays."""

    path: Path
    spec: dict
    steps: np.ndarray
    curve: dict[str, np.ndarray]

    @property
    def key(self) -> tuple[str, str, int]:
        return self.spec["env"], self.spec["obs_type"], int(self.spec["size"])

    @property
    def algo(self) -> str:
        return self.spec["algo"]

    @property
    def seeds(self) -> list[int]:
        return list(self.spec["seeds"])

    @property
    def eval_interval(self) -> int:
        return int(self.steps[0])


def read_curve(path: Path) -> tuple[np.ndarray, list[int], dict[str, np.ndarray]]:
    """curve.csv -> (steps, seeds, column -> (n_seeds, n_evals)); DataError if ragged."""
    if not path.is_file():
        raise DataError(f"{path.parent}: run folder has no curve.csv (was it trained?)")
    lines = path.read_text().strip().splitlines()
    header = lines[0].split(",") if lines else []
    if header != ["step", "seed", *CURVE_COLUMNS]:
        raise DataError(f"{path}: unexpected columns {header}")
    if len(lines) < 2:
        raise DataError(f"{path}: learning curve is empty")
    try:
        rows = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    except ValueError:
        raise DataError(f"{path}: learning curve has a non-numeric or missing cell") from None
    if rows.ndim != 2 or rows.shape[1] != 2 + len(CURVE_COLUMNS):
        raise DataError(f"{path}: learning curve rows must have {2 + len(CURVE_COLUMNS)} cells")
    seeds = sorted({int(s) for s in rows[:, 1]})
    per_seed = [rows[rows[:, 1] == s] for s in seeds]
    lengths = {len(r) for r in per_seed}
    if len(lengths) != 1:
        raise DataError(f"{path}: curves of different lengths across seeds "
                        f"({', '.join(f'seed {s}: {len(r)}' for s, r in zip(seeds, per_seed))})")
    steps = per_seed[0][:, 0]
    if any(not np.array_equal(r[:, 0], steps) for r in per_seed):
        raise DataError(f"{path}: seeds were evaluated at different steps")
    if not np.allclose(np.diff(steps), steps[0]):
        raise DataError(f"{path}: evaluations are not evenly spaced")
    cols = {c: np.stack([r[:, 2 + i] for r in per_seed]) for i, c in enumerate(CURVE_COLUMNS)}
    return steps, seeds, cols


def _json(path: Path, keys: Sequence[str]) -> dict:
    """A JSON object with the given keys, or one DataError line."""
    try:
        obj = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise DataError(f"{path}: unreadable JSON ({exc})") from None
    missing = [k for k in keys if not isinstance(obj, dict) or k not in obj]
    if missing:
        raise DataError(f"{path}: missing {', '.join(missing)}")
    return obj


def load_runs(runs_dir: str | Path) -> list[RunData]:
    """Every run folder under ``runs_dir`` (each immediate sub-folder is one run); several
    folders may be given separated by commas."""
    roots = [Path(r) for r in str(runs_dir).split(",") if r]
    for root in roots:
        if not root.is_dir():
            raise UserError(f"runs folder {root} does not exist")
    runs = []
    folders = [p for root in roots for p in sorted(root.iterdir())
               if p.is_dir() and not p.name.startswith(".")]
    for d in folders:
        info = d / "run.json"
        if not info.is_file():
            raise DataError(f"{d}: run folder has no run.json (the run did not finish)")
        spec = _json(info, ("env", "algo", "obs_type", "size", "seeds", "data"))
        steps, seeds, cols = read_curve(d / "curve.csv")
        if seeds != sorted(spec["seeds"]):
            raise DataError(f"{d}: curve.csv has seeds {seeds}, run.json {spec['seeds']}")
        order = [seeds.index(s) for s in spec["seeds"]]
        runs.append(RunData(d, spec, steps, {c: v[order] for c, v in cols.items()}))
    if not runs:
        raise UserError(f"runs folder {runs_dir} holds no runs")
    return runs


# ----------------------------------------------------------------------------- statistics

def paired_bootstrap(diff: np.ndarray, rng: np.random.Generator, samples: int = 10000,
                     level: float = 0.95) -> tuple[float, float, float]:
    """Mean of per-seed differences and its percentile bootstrap interval (resampling seeds)."""
    d = np.asarray(diff, dtype=np.float64)
    means = d[rng.integers(0, len(d), size=(samples, len(d)))].mean(axis=1)
    a = (1 - level) / 2
    lo, hi = np.quantile(means, [a, 1 - a])
    return float(d.mean()), float(lo), float(hi)


def run_numbers(run: RunData, zero_return: float, cfg: ReportConfig) -> dict:
    """Table II cells of one setting x algorithm plus the per-seed finals they rest on.

    Paper metrics (PAPER.md section 6) on the seed-averaged curve; beside them the raw final
    return, final tip distance, the return normalised by the zero-action return (-1 = as bad as
    doing nothing, 0 = perfect), saturation share and overestimation (mean Q minus realised
    discounted return) over the same final window.
    """
    ret, n_final = run.curve["return"], final_window(cfg.final_steps, run.eval_interval)
    try:
        m = curve_metrics(ret, run.eval_interval, cfg.final_steps, cfg.settle_eps)
        per_seed = [curve_metrics(r, run.eval_interval, cfg.final_steps, cfg.settle_eps) for r in ret]
    except ValueError as exc:
        raise DataError(f"{run.path}: {exc} (report.final_steps = {cfg.final_steps})") from None
    final = lambda col: run.curve[col][:, -n_final:].mean(axis=1)  # noqa: E731
    raw = final("return")
    over = final("mean_q") - final("discounted_return")
    return {
        "n_seeds": len(run.seeds), "seeds": run.seeds,
        "rise_time": m.rise_time, "settling_time": m.settling_time, "final_return": m.final_return,
        "raw_final_return": float(raw.mean()), "raw_final_return_std": float(raw.std()),
        "zero_normalised_return": float(raw.mean() / abs(zero_return)),
        "final_distance": float(final("final_distance").mean()),
        "saturation_share": float(final("saturation_share").mean()),
        "overestimation": float(over.mean()),
        "per_seed": {"raw_final_return": raw.tolist(),
                     "final_return": [p.final_return for p in per_seed],
                     "final_distance": final("final_distance").tolist()},
    }


def paired(numbers: dict, cfg: ReportConfig, key: tuple) -> dict | None:
    """ML-DDPG minus DDPG on the same ERD, seed by seed (seeds both algorithms ran)."""
    if not all(a in numbers for a in PAIRED):
        return None
    d, m = numbers["ddpg"], numbers["mlddpg"]
    common = [s for s in m["seeds"] if s in d["seeds"]]
    if not common:
        return None
    out: dict = {"n_pairs": len(common)}
    for i, name in enumerate(("raw_final_return", "final_return", "final_distance")):
        diff = np.array([m["per_seed"][name][m["seeds"].index(s)] - d["per_seed"][name][d["seeds"].index(s)]
                         for s in common])
        rng = numpy_rng(cfg.seed, f"bootstrap/{'/'.join(map(str, key))}/{i}")
        mean, lo, hi = paired_bootstrap(diff, rng, cfg.bootstrap_samples)
        out[name] = {"mean": mean, "ci_low": lo, "ci_high": hi}
    return out


# ----------------------------------------------------------------------------- probe

def r_squared(features: np.ndarray, target: np.ndarray, block: int = 50) -> np.ndarray:
    """Linear probe (PAPER.md section 8, "what representation is learned"): least squares of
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


def input_weight_share(state_layer, index: Sequence[int]) -> np.ndarray:
    """Per seed, the share of layer-1 weight magnitude on the inputs at ``index``, measured on
    the batch-normalised inputs (|gamma_i W_ij|), so input scale does not count."""
    w = state_layer.linear.weight.detach().abs()
    if state_layer.norm is not None:
        w = w * state_layer.norm.weight.detach().abs().transpose(1, 2)
    w = w.sum(dim=2).numpy()  # (K, n_in)
    return w[:, list(index)].sum(axis=1) / w.sum(axis=1)


def probe_run(policy, data, obs_type: str, size: int, samples: int, noise_index: Sequence[int]) -> dict:
    """R^2 of the internal state from each network's learned state on ERD transitions outside
    the run's training prefix (the prefix's tail when the ERD has nothing beyond it)."""
    import torch

    held_out = data.size - size >= samples
    lo = size if held_out else max(0, min(size, data.size) - samples)
    obs = data.obs(obs_type)[0][lo : lo + samples]
    state = data.arrays["state"][lo : lo + samples]
    out: dict = {"held_out": bool(held_out), "samples": int(len(obs))}
    with torch.no_grad():
        x = torch.from_numpy(np.ascontiguousarray(obs, dtype=np.float32))
        x = x.unsqueeze(0).expand(len(policy.seeds), -1, -1)
        for name, net in (("actor", policy.actor), ("critic", policy.critic)):
            feats = net.state.eval()(x).numpy().astype(np.float64)
            out[f"{name}_r2"] = float(np.mean([r_squared(f, state).mean() for f in feats]))
    if noise_index:
        out["noise_weight_share"] = float(input_weight_share(policy.actor.state, noise_index).mean())
    return out


# ----------------------------------------------------------------------------- figures

def save_png(fig, path: str | Path) -> Path:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, metadata={"Software": None})
    plt.close(fig)
    with atomic_open(path, "wb") as f:
        f.write(buf.getvalue())
    return Path(path)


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
                if r.key[1:] != (obs, size):
                    continue
                ret, x = r.curve["return"], r.steps / 1000
                mean, std = ret.mean(0), ret.std(0)
                line, = ax.plot(x, mean, label=f"{ALGO_NAMES.get(r.algo, r.algo)} ({len(r.seeds)} seeds)")
                ax.fill_between(x, mean - std, mean + std, color=line.get_color(), alpha=0.25, lw=0)
            ax.set_title(f"{env}, o_{obs}, ERD {_size(size)}", fontsize=9)
            ax.set_xlabel("learning steps [1000]")
            if j == 0:
                ax.set_ylabel("evaluation return")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.tight_layout()
    return save_png(fig, path)


def fig4(roll, task, seeds: Sequence[int], title: str, path: str | Path) -> Path:
    """Fig. 4: the tip's x coordinate against its reference, and action 1, every seed."""
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    dt = task.control_dt
    for k, seed in enumerate(seeds):
        n = int(roll.valid[k].sum())
        names, xs = task.series(roll.state[k, : n + 1])["tip/x"]
        t = np.arange(n + 1) * dt
        if k == 0:
            ax1.plot(t, xs[:, 1], "k--", lw=1.2, label="reference")
        ax1.plot(t, xs[:, 0], lw=1, alpha=0.8, label=f"seed {seed}")
        ax2.plot(np.arange(n) * dt, roll.control[k, :n, 0], lw=0.8, alpha=0.8, label=f"seed {seed}")
    ax1.set_ylabel("tip x [m]")
    ax2.set_ylabel("u_1 (applied)")
    ax2.set_xlabel("time [s]")
    ax1.set_title(title, fontsize=9)
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
    ax1.legend(fontsize=7, ncol=3)
    fig.tight_layout()
    return save_png(fig, path)


# ----------------------------------------------------------------------------- the report

def _size(n: int) -> str:
    return f"{n / 1000:g}K"


def _fmt(v: float | None, digits: int = 2) -> str:
    return "-" if v is None or not np.isfinite(v) else f"{v:.{digits}f}"


def load_evals(evals_dir: str | Path) -> dict[tuple, dict]:
    """`mlddpg eval` results (``*/eval.json``) keyed like the table: ((env, obs, size), algo)."""
    root, out = Path(evals_dir), {}
    for path in sorted(root.glob("*/eval.json")) if root.is_dir() else []:
        e = _json(path, ("env", "obs_type", "size", "algo", "seeds"))
        out[((e["env"], e["obs_type"], int(e["size"])), e["algo"])] = e
    return out


def _markdown(table: dict, zero: dict, probes: dict, evals: dict, figures: list[str],
              cfg: ReportConfig) -> str:
    lines = ["# mlddpg report", "",
             f"Metrics of PAPER.md section 6 (c = {cfg.final_steps} steps, eps = {cfg.settle_eps}); "
             "times in thousands of learning steps; `ours / paper`.", "",
             "## Table II", "",
             "| env | obs | ERD | algo | seeds | tau_rise | tau_s | R_f |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for key, algos in table.items():
        for algo, n in algos["algos"].items():
            paper = PAPER_TABLE2.get(key, {}).get(algo)
            cells = [_fmt(n["rise_time"] / 1000, 1), _fmt(n["settling_time"] / 1000, 1),
                     _fmt(n["final_return"], 2)]
            if paper:
                cells = [f"{c} / {v:g}" for c, v in zip(cells, paper)]
            lines.append(f"| {key[0]} | {key[1]} | {_size(key[2])} | {ALGO_NAMES[algo]} | {n['n_seeds']} | "
                         + " | ".join(cells) + " |")
    lines += ["", "## Beyond the paper's normalisation", "",
              "The paper divides each curve by its own worst value, which rewards a run that collapses "
              "early. Here also: the raw final return (mean +- std over seeds), the final tip distance, "
              "the return divided by |zero-action return| on the same reference (-1 = no better than "
              "doing nothing, 0 = perfect), the share of actions beyond the saturation bound and the "
              "critic's overestimation (mean Q minus realised discounted return), all over the last "
              f"{cfg.final_steps} steps.", "",
              "| env | obs | ERD | algo | raw R | tip distance [m] | R / abs(R_zero) | saturated "
              "| overestimation |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for key, algos in table.items():
        for algo, n in algos["algos"].items():
            lines.append(f"| {key[0]} | {key[1]} | {_size(key[2])} | {ALGO_NAMES[algo]} | "
                         f"{n['raw_final_return']:.1f} +- {n['raw_final_return_std']:.1f} | "
                         f"{n['final_distance']:.3f} | {n['zero_normalised_return']:.3f} | "
                         f"{n['saturation_share']:.3f} | {n['overestimation']:.1f} |")
    lines += ["", "Zero-action return on the evaluation reference: "
              + ", ".join(f"{env} {v:.1f}" for env, v in zero.items()), "",
              "## Paired comparison: ML-DDPG minus DDPG, seed by seed on the same ERD", "",
              f"Mean difference and {cfg.bootstrap_samples}-sample bootstrap 95% interval over seeds "
              "(positive return = ML-DDPG better; negative distance = ML-DDPG closer).", "",
              "| env | obs | ERD | pairs | raw final return | normalised R_f | final tip distance |",
              "| --- | --- | --- | --- | --- | --- | --- |"]
    for key, algos in table.items():
        p = algos.get("paired")
        if p is None:
            continue
        c = lambda m: f"{m['mean']:+.3g} [{m['ci_low']:+.3g}, {m['ci_high']:+.3g}]"  # noqa: E731
        lines.append(f"| {key[0]} | {key[1]} | {_size(key[2])} | {p['n_pairs']} | "
                     f"{c(p['raw_final_return'])} | {c(p['final_return'])} | {c(p['final_distance'])} |")
    if evals:
        lines += ["", "## Final policies (`mlddpg eval`)", "",
                  "One greedy episode per seed on the evaluation reference after the last learning step "
                  "(Fig. 4 and the Rerun recording of each are beside its eval.json).", "",
                  "| env | obs | ERD | algo | seeds | return (mean, min, max) | tip distance at the end |",
                  "| --- | --- | --- | --- | --- | --- | --- |"]
        for (key, algo), e in sorted(evals.items(), key=lambda kv: (kv[0][0][0], kv[0][0][1] != "unrelated",
                                                                    kv[0][0][2], kv[0][1])):
            r = [s["return"] for s in e["seeds"]]
            dist = np.mean([s["final_distance"] for s in e["seeds"]])
            lines.append(f"| {key[0]} | {key[1]} | {_size(key[2])} | {ALGO_NAMES[algo]} | {len(r)} | "
                         f"{np.mean(r):.1f} ({min(r):.1f}, {max(r):.1f}) | {dist:.3f} |")
    lines += ["", "## Representation probe", "",
              "R^2 of a linear fit from the learned first-layer state to the true internal state "
              "(mean over state dimensions and seeds) on ERD transitions outside the training "
              "prefix; for o_unrelated also the share of layer-1 weight magnitude on the noise "
              "inputs (on batch-normalised inputs; a layer that ignores its inputs' meaning gives "
              "the noise inputs' share of the inputs).", "",
              "| env | obs | ERD | algo | actor R^2 | critic R^2 | noise weight share | held out |",
              "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for (key, algo), pr in probes.items():
        lines.append(f"| {key[0]} | {key[1]} | {_size(key[2])} | {ALGO_NAMES[algo]} | "
                     f"{pr['actor_r2']:.3f} | {pr['critic_r2']:.3f} | "
                     f"{_fmt(pr.get('noise_weight_share'), 3)} | "
                     f"{'yes' if pr['held_out'] else 'no (prefix tail)'} |")
    lines += ["", "## Figures", ""] + [f"![{f}]({f})" for f in figures] + [""]
    return "\n".join(lines)


def build_report(runs_dir: str | Path, out: str | Path, params: Params, cfg: ReportConfig,
                 probe: bool = True) -> dict:
    """Read every run under ``runs_dir``; write report.md, fig3-<env>.png, metrics.json in ``out``."""
    from mlddpg import erd as erd_mod
    from mlddpg.envs import make_builders
    from mlddpg.evaluate import load_policy, zero_action_return

    runs = load_runs(runs_dir)
    out = Path(out)
    envs = sorted({r.key[0] for r in runs})
    zero = {env: zero_action_return(env, params) for env in envs}
    table: dict = {}
    for r in sorted(runs, key=lambda r: (r.key[0], r.key[1] != "unrelated", r.key[2], r.algo)):
        entry = table.setdefault(r.key, {"algos": {}})
        if r.algo in entry["algos"]:
            raise DataError(f"{r.path}: a second {r.algo} run for {r.key}")
        entry["algos"][r.algo] = run_numbers(r, zero[r.key[0]], cfg)
    for key, entry in table.items():
        entry["paired"] = paired(entry["algos"], cfg, key)
    probes: dict = {}
    if probe:
        cache: dict = {}
        for r in sorted(runs, key=lambda r: (r.key[0], r.key[1] != "unrelated", r.key[2], r.algo)):
            data_path = r.spec["data"]
            if data_path not in cache:
                cache[data_path] = erd_mod.load(data_path)
            b = make_builders(r.key[0], params)[r.key[1]]
            noise = (range(b.core_dim, b.core_dim + b.n_noise) if r.key[1] == "unrelated" else ())
            probes[(r.key, r.algo)] = probe_run(load_policy(r.path, params), cache[data_path], r.key[1],
                                                r.key[2], cfg.probe_samples, noise)
    figures = [f"figures/fig3-{env}.png" for env in envs]
    for env, name in zip(envs, figures):
        fig3(runs, env, out / name)
    metrics: dict = {"zero_action_return": zero}
    for key, entry in table.items():
        node = metrics.setdefault(key[0], {}).setdefault(key[1], {}).setdefault(str(key[2]), {})
        for algo, n in entry["algos"].items():
            node[algo] = {k: v for k, v in n.items() if k not in ("per_seed", "seeds")}
            if (key, algo) in probes:
                node[algo]["probe"] = probes[(key, algo)]
        if entry["paired"] is not None:
            node["paired"] = entry["paired"]
    write_text(out / "metrics.json", json.dumps(metrics, indent=2) + "\n")
    evals = load_evals(cfg.evals)
    write_text(out / "report.md", _markdown(table, zero, probes, evals, figures, cfg))
    return metrics
