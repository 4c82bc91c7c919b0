"""docs/results/README.md's tables from two reports' metrics.json: this run beside the previous.

    python studies/results/results_tables.py docs/results/metrics.json docs/results/previous/metrics.json

Prints markdown: Table II (now (previous) / paper, the paper's metrics on the seed-averaged
curve), the same metrics per seed (mean and 95% t-interval), the paired ML-DDPG minus DDPG
differences with n and the interval's method, and the paper's headline percentages. The
previous report may predate per-seed values and t-intervals: its cells are shown as it gives
them (its intervals were percentile bootstrap intervals).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from mlddpg.config.algorithms import label
from mlddpg.report.stats import interval_cell, method_cell
from mlddpg.report.studies import results


def _num(v, scale=1.0, digits=1) -> str:
    return "-" if v is None else f"{v / scale:.{digits}f}"


def table2(now: dict, before: dict) -> list[str]:
    lines = ["| env | obs | ERD | algo | tau_rise | tau_s | tau_s robust | R_f | raw R | tip distance |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for env, obs, size, node in results.settings(now):
        old = results.previous(before, env, obs, size)
        for algo in ("ddpg", "mlddpg"):
            n, o = node.get(algo), old.get(algo, {})
            if n is None:
                continue
            paper = results.paper_cells(env, obs, size, algo)
            cells = []
            for i, (k, scale, digits) in enumerate((("rise_time", 1000, 1), ("settling_time", 1000, 1))):
                cell = f"{_num(n[k], scale, digits)} ({_num(o.get(k), scale, digits)})"
                cells.append(cell + (f" / {paper[i]:g}" if paper else ""))
            cells.append(_num(n["settling_time_robust"], 1000))
            r_f = f"{n['final_return']:.2f} ({_num(o.get('final_return'), digits=2)})"
            cells.append(r_f + (f" / {paper[2]:g}" if paper else ""))
            std, was = _num(n["raw_final_return_std"], digits=0), _num(o.get("raw_final_return"), digits=0)
            cells.append(f"{n['raw_final_return']:.0f} +- {std} ({was})")
            cells.append(f"{n['final_distance']:.3f} ({_num(o.get('final_distance'), digits=3)})")
            lines.append(f"| {env} | {obs} | {size // 1000}K | {label(algo)} | " + " | ".join(cells) + " |")
    return lines


def per_seed(now: dict) -> list[str]:
    lines = ["| env | obs | ERD | algo | n, interval | tau_rise | tau_s | R_f |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for env, obs, size, node in results.settings(now):
        for algo in ("ddpg", "mlddpg"):
            n = node.get(algo)
            if n is None:
                continue
            lines.append(f"| {env} | {obs} | {size // 1000}K | {label(algo)} | "
                         f"{method_cell(n['seed_rise_time'])} | "
                         f"{interval_cell(n['seed_rise_time'], 1000, 1)} | "
                         f"{interval_cell(n['seed_settling_time'], 1000, 1)} | "
                         f"{interval_cell(n['seed_final_return'], digits=2)} |")
    return lines


def paired(now: dict, before: dict) -> list[str]:
    lines = ["| env | obs | ERD | n, interval | raw R | (previous, its own method) | R_f "
             "| R_f of the seed-averaged curves | tip distance |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for env, obs, size, node in results.settings(now):
        p = node.get("paired")
        if p is None:
            continue
        old = results.previous(before, env, obs, size).get("paired", {})
        prev_cell = interval_cell(old.get("raw_final_return"), digits=0, signed=True)
        flip = " (sign differs)" if p["final_return"].get("sign_differs") else ""
        lines.append(f"| {env} | {obs} | {size // 1000}K | {method_cell(p['raw_final_return'])} | "
                     f"{interval_cell(p['raw_final_return'], digits=0, signed=True)} | {prev_cell} | "
                     f"{interval_cell(p['final_return'], digits=2, signed=True)} | "
                     f"{p['final_return']['of_seed_averaged_curves']:+.2f}{flip} | "
                     f"{interval_cell(p['final_distance'], digits=2, signed=True)} |")
    return lines


def headline(now: dict) -> list[str]:
    lines = ["| obs | number | ours | the paper's Table II, same formula | the paper states |",
             "| --- | --- | --- | --- | --- |"]
    for obs, name, values in results.headline_rows(now):
        cells = ["-" if v is None else f"{v:+.1f}%" for v in values]
        lines.append(f"| o_{obs} | {name.replace('_', ' ')} | " + " | ".join(cells) + " |")
    return lines


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("now", type=Path)
    ap.add_argument("previous", type=Path)
    args = ap.parse_args()
    now, before = json.loads(args.now.read_text()), json.loads(args.previous.read_text())
    for title, rows in (("Table II", table2(now, before)), ("Per seed", per_seed(now)),
                        ("Paired", paired(now, before)), ("Headline", headline(now))):
        print(f"### {title}\n\n" + "\n".join(rows) + "\n")


if __name__ == "__main__":
    main()
