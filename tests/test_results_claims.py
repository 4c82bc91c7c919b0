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


def test_the_paper_s_numbers_quoted_are_the_paper_s():
    from mlddpg.report.paper_numbers import PAPER_HEADLINE, PAPER_TABLE2

    u, r = PAPER_HEADLINE["unrelated"], PAPER_HEADLINE["redundant"]
    assert f"+{u[0]}% final performance on o_unrelated, +{r[0]}% on o_redundant" in _flat(PAGES["README.md"])
    page = _flat(PAGES["docs/results/README.md"])
    pct = lambda v: f"{v:+.1f}%"  # noqa: E731
    assert (f"the paper states {', '.join(map(pct, u))} on o_unrelated and "
            f"{', '.join(map(pct, r))} on o_redundant") in page
    rf = {a: " / ".join(f"{PAPER_TABLE2[('arm2', 'unrelated', n)][a][2]:.2f}" for n in (15000, 30000, 90000))
          for a in ("ddpg", "mlddpg")}
    assert f"the paper's Table II gives DDPG {rf['ddpg']} and ML-DDPG {rf['mlddpg']} on o_unrelated" in page
