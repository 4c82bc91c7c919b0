"""Summarise the fidelity experiments of studies/fidelity/fidelity.sh (docs/results/fidelity.md).

    python studies/fidelity/fidelity_table.py [--fidelity data/fidelity] [--baseline data/runs]

Each experiment folder gets `mlddpg report`'s numbers (``report.build_report`` on its runs; an
octopus experiment's ML-DDPG runs are paired with the defaults' DDPG runs from ``--baseline``,
i.e. `make paper`'s). Beside them: the exploration data of each plant setting, from a fresh
collection with the experiment's plant constants (collections are deterministic, so it is the
experiment's ERD prefix). Prints markdown tables and writes them to FIDELITY/summary.md.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import numpy as np

from mlddpg.common.atomic import write_text
from mlddpg.config.params import load_params
from mlddpg.data.collect import collect
from mlddpg.envs.make import with_plant
from mlddpg.report.document import build_report
from mlddpg.report.figures import mean_curves
from mlddpg.report.stats import RunNumbers, interval_cell, raw_cell
from mlddpg.report.studies import fidelity
from mlddpg.runs.folders import load_runs


def _stage(exp: Path, baseline: Path) -> Path:
    """A runs folder for the report: the experiment's runs, plus for an octopus experiment
    without DDPG runs of its own the defaults' DDPG runs (links) to pair with."""
    staged = exp / "report-runs"
    staged.mkdir(exist_ok=True)
    for run in sorted((exp / "data" / "runs").iterdir()):
        link = staged / run.name
        if not link.exists():
            link.symlink_to(run.resolve())
        pair = run.name.replace("-mlddpg", "-ddpg")
        if run.name.startswith("octopus-") and run.name.endswith("-mlddpg") \
                and not (exp / "data" / "runs" / pair).is_dir():
            ddpg = baseline / pair
            if not ddpg.is_dir():
                sys.exit(f"{exp.name}: no baseline DDPG run {ddpg} to pair with (run `make paper`)")
            if not (staged / ddpg.name).exists():
                (staged / ddpg.name).symlink_to(ddpg.resolve())
    return staged


def _report(exp: Path, baseline: Path, params) -> dict:
    cfg = dataclasses.replace(params.report, evals=str(exp / "data" / "eval"),
                              fqe=str(exp / "data" / "fqe"))  # the experiment's own (none)
    return build_report(_stage(exp, baseline), exp / "report", params, cfg, probe=False)


def arm_data(params, plant: dict, size: int = 30000) -> dict:
    """The arm's exploration data (``fidelity.arm_exploration``) of a fresh collection."""
    erd = collect(with_plant(params, "arm2", plant), "arm2", size, 0)
    return fidelity.arm_exploration(erd.arrays["state"], erd.arrays["action"])


def octopus_data(params, plant: dict, size: int = 10000) -> dict:
    """The octopus's exploration data (``fidelity.octopus_exploration``) of a fresh collection."""
    erd = collect(with_plant(params, "octopus", plant), "octopus", size, 0)
    return fidelity.octopus_exploration(erd.arrays)


def _cell(m: dict, key: str, scale: float = 1.0, digits: int = 1) -> str:
    v = m.get(key)
    return "-" if v is None or not np.isfinite(v) else f"{v / scale:.{digits}f}"


def _ci(p: dict | None, key: str) -> str:
    if p is None:
        return "-"
    return interval_cell(p[key])


def tables(results: dict) -> list[str]:
    lines = ["| experiment | setting | algo | tau_rise | tau_s | tau_s robust | R_f | raw R | "
             "gain over zero action | tip distance | beyond limits | beyond +-5 | ended by task |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    paired = ["| experiment | setting | pairs | ML-DDPG - DDPG raw R | R_f | tip distance |",
              "| --- | --- | --- | --- | --- | --- |"]
    for name, metrics in results.items():
        for env in metrics["zero_action_return"]:   # every env the report read; its table, if any
            for obs, by_size in metrics.get(env, {}).items():
                for size, node in by_size.items():
                    setting = f"{env} o_{obs} {int(size) // 1000}K"
                    for algo in ("ddpg", "mlddpg"):
                        if algo not in node:
                            continue
                        m = node[algo]
                        lines.append(
                            f"| {name} | {setting} | {algo} | {_cell(m, 'rise_time', 1000)} | "
                            f"{_cell(m, 'settling_time', 1000)} | "
                            f"{_cell(m, 'settling_time_robust', 1000)} | "
                            f"{_cell(m, 'final_return', digits=2)} | "
                            f"{raw_cell(RunNumbers.from_json(m))} | "
                            f"{_cell(m, 'gain_over_zero_action', digits=3)} | "
                            f"{_cell(m, 'final_distance', digits=3)} | "
                            f"{_cell(m, 'limit_share', digits=3)} | "
                            f"{_cell(m, 'saturation_share', digits=3)} | "
                            f"{_cell(m, 'terminated_share', digits=2)} / "
                            f"{_cell(m, 'final_terminated_share', digits=2)} |")
                    p = node.get("paired")
                    if p is not None:
                        paired.append(f"| {name} | {setting} | {p['n_pairs']} | "
                                      f"{_ci(p, 'raw_final_return')} | {_ci(p, 'final_return')} | "
                                      f"{_ci(p, 'final_distance')} |")
    return lines + [""] + paired


def data_tables(params, results_plants: dict) -> list[str]:
    lines = ["| experiment | theta_1 std [rad] | theta_1 beyond 0.5 rad | action std | "
             "limit at ... std |", "| --- | --- | --- | --- | --- |"]
    octo = []
    for name, (env, plant) in results_plants.items():
        if env == "arm2":
            d = arm_data(params, plant)
            lines.append(f"| {name} | {d['theta1_std']:.3f} | {d['theta1_beyond_0.5']:.3f} | "
                         f"{', '.join(f'{s:.3f}' for s in d['action_std'])} | {d['limit_in_std']:.2f} |")
        elif env == "octopus":   # one row per experiment, with its own exploration
            octo = octo or ["", "| octopus exploration | OU | episodes | touch share | nearest D "
                            "per episode: median, min | steps within 1 m / 1.5 m | activation "
                            "mean / std | at 0 or 1 |", "| --- | --- | --- | --- | --- | --- | --- | --- |"]
            d = octopus_data(params, plant)
            ou = ", ".join(f"{k} {v}" for k, v in plant.get("ou", {}).items())
            octo.append(f"| {name} | {ou} | {d['episodes']} | {d['touch_share']:.3f} | "
                        f"{d['nearest_median']:.2f}, {d['nearest_min']:.2f} | "
                        f"{d['steps_within_1m']:.4f} / {d['steps_within_1.5m']:.3f} | "
                        f"{d['activation_mean']:.3f} / {d['activation_std']:.3f} | "
                        f"{d['at_bounds']:.3f} |")
    return (lines if len(lines) > 2 else []) + octo


def per_run(exp: Path) -> dict:
    """Per (setting, algo) of the experiment's own runs: ``fidelity.run_summary``."""
    return {(run.key, run.algo): fidelity.run_summary(run) for run in load_runs(exp / "report-runs")
            if run.path.resolve().parent == (exp / "data" / "runs").resolve()}  # not a linked baseline


def reach_tables(runs: dict) -> list[str]:
    """Per plant, experiment, setting and algorithm: the first learning step (thousands) at
    which the seed-mean curve, averaged over 1,000 steps, reaches each raw return level of
    ``fidelity.LEVELS`` (``metrics.first_reach``)."""
    lines: list[str] = []
    for env, levels in fidelity.LEVELS.items():
        rows = [(name, key, algo, r) for name, by_run in runs.items()
                for (key, algo), r in sorted(by_run.items()) if key[0] == env]
        if not rows:
            continue
        lines += ["| experiment | setting | algo | " + " | ".join(f"first reaches {v}" for v in levels)
                  + " |", "| --- | --- | --- | " + " | ".join("---" for _ in levels) + " |"]
        for name, key, algo, r in rows:
            cells = ["never" if at is None else f"{at / 1000:.1f}" for at in r["reach"]]
            lines.append(f"| {name} | {key[0]} o_{key[1]} {key[2] // 1000}K | {algo} | "
                         + " | ".join(cells) + " |")
        lines.append("")
    return lines


def _change(m: dict) -> str:
    """The experiment minus the defaults, seed by seed: mean [95% t-interval] (n)."""
    return interval_cell(m, digits=1, signed=True) + (f" ({m['n']})" if m["n"] >= 3 else " (values)")


def change_tables(runs: dict, samples: int = 10000) -> list[str]:
    """Each experiment minus the defaults, seed by seed, per algorithm: raw final return per
    1000 control steps, and each seed's own rise and settling time (thousands of steps)."""
    lines = ["| experiment | setting | algo | change - defaults, raw R / 1000 steps | "
             "change in per-seed tau_rise | change in per-seed tau_s | worst mean R_j | "
             "mean Q / realised G |", "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for name, by_run in runs.items():
        for (key, algo), r in sorted(by_run.items()):
            changes = fidelity.defaults_change(runs, name, key, algo, samples)
            cells = ["-"] * 3 if changes is None else [_change(m) for m in changes]
            lines.append(f"| {name} | {key[0]} o_{key[1]} {key[2] // 1000}K | {algo} | "
                         f"{' | '.join(cells)} | {r['worst']:.0f} | {r['q_over_g']:.2f} |")
    return lines


def _hier(h: dict) -> str:
    """"mean [hierarchical 95%] / [t over ERD means]" of ``fidelity.over_erds``."""
    cell = lambda m: interval_cell(m, digits=1, signed=True)  # noqa: E731
    return f"{cell(h)} / {cell(h['over_groups'])}"


def erd_tables(runs: dict, samples: int = 10000) -> list[str]:
    """The independent ERDs (erd-s*): ML-DDPG minus DDPG seed by seed inside every ERD, and
    each algorithm's data-size trend (``fidelity.erd_trend``), each over ERDs then seeds."""
    erds = fidelity.erd_names(runs)
    if len(erds) < 2:
        return []
    keys, raw = fidelity.erd_raw(runs, erds)
    lines = [f"Independent ERDs: {', '.join(erds)}; raw final return per 1000 control steps; "
             "mean [95% hierarchical bootstrap, ERDs then seeds] / [95% t-interval over the ERD "
             "means, df = ERDs - 1]", "",
             "| setting | ERDs x seeds | ML-DDPG - DDPG | per ERD (mean of 5 paired differences) |",
             "| --- | --- | --- | --- |"]
    for k in keys:
        diffs = fidelity.erd_differences(raw, erds, k)
        per = ", ".join(f"{d.mean():+.1f}" for d in diffs)
        lines.append(f"| {k[0]} o_{k[1]} {k[2] // 1000}K | {len(erds)} x {len(diffs[0])} | "
                     f"{_hier(fidelity.over_erds(diffs, f'erd/{k}', samples))} | {per} |")
    lines += ["", "| algo | prefix | mean raw R | change from the smaller prefix |",
              "| --- | --- | --- | --- |"]
    for algo in ("ddpg", "mlddpg"):
        for size, level, step in fidelity.erd_trend(raw, erds, keys, algo, samples):
            lines.append(f"| {algo} | {size // 1000}K | {_hier(level)} | "
                         f"{'-' if step is None else _hier(step)} |")
    return lines


FAMILIES = ("abl-", "erd-", "octo-abl-")  # experiments drawn together, one figure each


def figures(exps: list[Path], out: Path) -> list[Path]:
    """FIDELITY/curves-<family>.png: one panel per setting and algorithm, one line per
    experiment of the family."""
    written = []
    for family in FAMILIES:
        panels: dict[str, dict[str, tuple]] = {}
        for exp in (e for e in exps if e.name.startswith(family)):
            for run in load_runs(exp / "data" / "runs"):
                env, obs, size = run.key
                title = f"{env} o_{obs} {size // 1000}K, {run.algo}"
                panels.setdefault(title, {})[exp.name] = (run.steps, run.curve["return"])
        if panels:
            written.append(mean_curves(dict(sorted(panels.items())), out / f"curves-{family[:-1]}.png"))
    return written


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fidelity", default="data/fidelity", type=Path)
    ap.add_argument("--baseline", default="data/runs", type=Path)
    ap.add_argument("--params", default="params.yaml")
    ap.add_argument("--only", nargs="*", help="experiment names (default: every folder)")
    args = ap.parse_args()
    params = load_params(args.params)
    exps = [d for d in sorted(args.fidelity.iterdir()) if (d / "data" / "runs").is_dir()
            and (not args.only or d.name in args.only)]
    results, plants, runs = {}, {}, {}
    for exp in exps:
        results[exp.name] = _report(exp, args.baseline, params)
        run = next(r for r in load_runs(exp / "report-runs") if r.spec.get("plant"))
        if not exp.name.startswith("erd-"):  # the data table collects ERD seed 0 (the defaults')
            plants[exp.name] = (run.key[0], run.spec["plant"])
        runs[exp.name] = per_run(exp)
    lines = tables(results) + [""] + change_tables(runs) + [""] + reach_tables(runs) + [""] \
        + erd_tables(runs) + [""] \
        + data_tables(params, plants)
    text = "\n".join(lines) + "\n"
    print(text)
    write_text(args.fidelity / "summary.md", text)
    write_text(args.fidelity / "summary.json", json.dumps(results, indent=2) + "\n")
    for path in figures(exps, args.fidelity):
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
