"""Wall time of every DVC stage of a pipeline run.

    dvc repro 2>&1 | python tools/stage_times.py --stamp run.log   # echo + timestamped log
    python tools/stage_times.py --table run.log                     # markdown table

A stage's time runs from its "Running stage" line to the next one (or the end of the log).
"""

from __future__ import annotations

import argparse
import re
import sys
import time
from collections import defaultdict

STAGE = re.compile(r"Running stage '([^']+)'")


def stamp(path: str) -> None:
    with open(path, "w", buffering=1) as log:
        for line in sys.stdin:
            sys.stdout.write(line)
            sys.stdout.flush()
            log.write(f"{time.time():.1f} {line}")
        log.write(f"{time.time():.1f} END\n")


def durations(path: str) -> list[tuple[str, float]]:
    events = []
    with open(path) as log:
        for line in log:
            t, _, text = line.partition(" ")
            m = STAGE.search(text)
            if m or text.strip() == "END":
                events.append((m.group(1) if m else None, float(t)))
    return [(name, events[i + 1][1] - t) for i, (name, t) in enumerate(events[:-1]) if name]


def table(path: str) -> str:
    rows = durations(path)
    groups: dict[str, float] = defaultdict(float)
    counts: dict[str, int] = defaultdict(int)
    for name, sec in rows:
        groups[name.split("@")[0]] += sec
        counts[name.split("@")[0]] += 1
    total = sum(groups.values())
    out = ["| stage group | stages | wall time [min] | share |", "| --- | --- | --- | --- |"]
    for g, sec in groups.items():
        out.append(f"| {g} | {counts[g]} | {sec / 60:.1f} | {sec / total:.0%} |")
    out.append(f"| **all** | {len(rows)} | {total / 60:.1f} | 100% |")
    out += ["", "| stage | wall time [s] |", "| --- | --- |"]
    out += [f"| {name} | {sec:.0f} |" for name, sec in rows]
    return "\n".join(out) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--stamp", metavar="LOG")
    ap.add_argument("--table", metavar="LOG")
    args = ap.parse_args()
    if args.stamp:
        stamp(args.stamp)
    elif args.table:
        sys.stdout.write(table(args.table))
    else:
        ap.error("give --stamp LOG or --table LOG")


if __name__ == "__main__":
    main()
