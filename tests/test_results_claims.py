"""What README.md and docs/results state of the decisive comparison (docs/method.md's
Endpoints) is what its result folder holds: the headline sentence is recomputed from
docs/results/fidelity/normalisation/summary.json's Holm families, and every table row the pages
quote from it is a row of its summary.md, so a republication cannot leave them stale."""

import json
from pathlib import Path

from mlddpg.report.studies import normalisation as nm

ROOT = Path(__file__).resolve().parents[1]
RESULT = ROOT / "docs" / "results" / "fidelity" / "normalisation"
SUMMARY = json.loads((RESULT / "summary.json").read_text())
TABLE = set((RESULT / "summary.md").read_text().splitlines())
PAGES = {name: (ROOT / name).read_text() for name in
         ("README.md", "docs/results/README.md", "docs/results/fidelity.md")}


def _flat(text: str) -> str:
    return " ".join(text.split())


def test_the_headline_sentence_is_the_families():
    sentence = nm.headline_sentence(SUMMARY["primary"])
    for name in ("README.md", "docs/results/README.md"):
        assert sentence in _flat(PAGES[name]), f"{name} does not state: {sentence}"


def test_every_quoted_row_is_the_result_folders():
    for name, text in PAGES.items():
        rows = [line for line in text.splitlines() if line.startswith("| ERD ")]
        assert name == "README.md" or rows, f"{name} quotes no row of the comparison"
        for row in rows:
            assert row in TABLE, f"{name}: {row} is not a row of {RESULT / 'summary.md'}"


def test_the_families_are_the_per_seed_values():
    """Each co-primary difference recomputed from the per-seed raw final returns."""
    for letter, base in nm.BASELINES.items():
        for setting, m in SUMMARY["primary"][letter]["members"].items():
            cell = SUMMARY["cells"][setting]
            diff = [a - b for a, b in zip(cell["mlddpg"]["values"]["raw_final_return"],
                                          cell[base]["values"]["raw_final_return"])]
            assert abs(sum(diff) / len(diff) - m["mean"]) < 1e-9, (letter, setting)
