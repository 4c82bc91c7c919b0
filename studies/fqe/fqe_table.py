"""The tables and figure of docs/results/fqe.md from the FQE study's fqe.json files
(studies/fqe/fqe_study.sh): summary.md (the report's FQE table, then estimate and truth per
snapshot, means over seeds), summary.json (the comparisons), fqe-vs-truth.png, and each
fqe.json copied as <run>.fqe.json. Usage: fqe_table.py FQE_DIR OUT_DIR"""

import json
import shutil
import sys
from pathlib import Path

from mlddpg.common.atomic import write_text
from mlddpg.report import fqe_section
from mlddpg.report.figures import fqe_scatter
from mlddpg.report.stats import number_cell as fmt
from mlddpg.report.studies import fqe_study
from mlddpg.runs.folders import load_runs


def per_snapshot(doc: dict) -> list[str]:
    lines = ["", f"### {Path(doc['run']).name}", "",
             "| policy | FQE (seed mean) | truth (seed mean) | FQE - truth |", "| --- | --- | --- | --- |"]
    for p in fqe_study.snapshot_gaps(doc):
        lines.append(f"| {p['name']} | {fmt(p['value'], 2)} | {fmt(p['truth'], 2)} | {fmt(p['gap'], 2)} |")
    return lines


def unevaluated(docs: list[dict]) -> list:
    """The judged runs that trained with evaluation off (data that name no env)."""
    roots = {Path(d["run"]).parent for d in docs}
    return [r for root in sorted(roots) for r in load_runs(root) if not r.evaluated]


def main(fqe_dir: str, out: str) -> None:
    docs = fqe_section.load(fqe_dir, [])
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    lines = ["# FQE study: the tables", "", "Written by studies/fqe/fqe_table.py from "
             f"{len(docs)} `mlddpg fqe` results (studies/fqe/fqe_study.sh)."]
    lines += fqe_section.section(docs, unevaluated(docs)) + ["", "## Per snapshot"]
    for d in docs:
        lines += per_snapshot(d)
        shutil.copy(d["file"], out_dir / f"{Path(d['run']).name}.fqe.json")
    lines += ["", "![FQE estimate against the truth](fqe-vs-truth.png)", ""]
    write_text(out_dir / "summary.md", "\n".join(lines))
    write_text(out_dir / "summary.json", json.dumps(fqe_section.metrics(docs), indent=2) + "\n")
    fqe_scatter(docs, out_dir / "fqe-vs-truth.png")
    print(f"wrote {out_dir}/summary.md, summary.json, fqe-vs-truth.png")


if __name__ == "__main__":
    main(*sys.argv[1:3])
