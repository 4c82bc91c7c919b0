"""The online runs beside the offline ones, from one report's metrics.json (docs/results/online.md).

    .venv/bin/python studies/online/online_table.py data/report/metrics.json [ENV]

Per observation type: the offline runs of every ERD size (the paper's protocol), the online runs
and offline learning on the online data (`--replay`), each algorithm's raw final return (mean
+- std over seeds), the paper's normalised R_f, tau_rise and tau_s (thousands of steps), the
final tip distance and the overestimation; then the online section's paired differences.
"""

from __future__ import annotations

import json
import sys

from mlddpg.config.algorithms import label
from mlddpg.report.stats import RunNumbers, raw_cell
from mlddpg.report.studies import online_study

NAMES = {"online": "online", "replay": "offline on the online data"}


def _row(obs: str, data: str, algo: str, entry: dict) -> str:
    """One run's row from its metrics.json entry (``report.stats.RunNumbers``)."""
    t = lambda v: "-" if v is None else f"{v / 1000:.1f}"  # noqa: E731
    n = RunNumbers.from_json(entry)
    return (f"| o_{obs} | {data} | {label(algo)} | {n.n_seeds} | "
            f"{raw_cell(n)} | {n.final_return:.3f} | "
            f"{t(n.rise_time)} | {t(n.settling_time)} | {n.final_distance:.3f} | "
            f"{n.overestimation:.1f} |")


def _comparison(obs: str, a: tuple, b: tuple, p: dict) -> str:
    name = lambda x: f"{label(x[1])} {NAMES[x[0]]}"  # noqa: E731
    c = lambda d: f"{d['mean']:+.1f} [{d['ci_low']:+.1f}, {d['ci_high']:+.1f}]"  # noqa: E731
    r = p["final_return"]
    return (f"| o_{obs} | {name(a)} minus {name(b)} | {p['n_pairs']} | "
            f"{c(p['raw_final_return'])} | {r['mean']:+.3f} [{r['ci_low']:+.3f}, "
            f"{r['ci_high']:+.3f}] |")


def table(m: dict, env: str) -> list[str]:
    lines = ["| obs | data | algo | seeds | raw final return | R_f | tau_rise | tau_s | "
             "tip distance [m] | overestimation |", "|" + " --- |" * 10]
    for obs in online_study.observation_types(m, env):
        for size, algo, n in online_study.offline_cells(m, env, obs):
            lines.append(_row(obs, f"ERD {size // 1000}K (offline)", algo, n))
        for mode, algo, n in online_study.online_cells(m, env, obs):
            lines.append(_row(obs, f"{NAMES[mode]} ({n['data_per_seed']:,} per seed)", algo, n))
    lines += ["", "| obs | comparison (first minus second) | pairs | raw final return | R_f |",
              "| --- | --- | --- | --- | --- |"]
    return lines + [_comparison(*c) for c in online_study.comparisons(m, env)]


if __name__ == "__main__":
    metrics = json.loads(open(sys.argv[1]).read())
    print("\n".join(table(metrics, sys.argv[2] if len(sys.argv) > 2 else "arm2")))
