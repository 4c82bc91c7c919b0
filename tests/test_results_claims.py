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


EARLIER = json.loads((ROOT / "docs" / "results" / "metrics.json").read_text())


def _near(quoted: str, value: float) -> bool:
    """A number as a page rounds it: within half a unit of its last digit of ``value``."""
    digits = len(quoted.split(".")[1]) if "." in quoted else 0
    return abs(float(quoted) - value) <= 0.5 * 10 ** -digits + 1e-9


def test_the_earlier_runs_bullets_are_its_metrics():
    """docs/results/README.md's first moved bullets (the paper protocol's run, post hoc) against
    that run's metrics.json: each quoted number within rounding of the recorded one."""
    page = _flat(PAGES["docs/results/README.md"])
    arm = EARLIER["arm2"]
    raw = {(o, n): arm[o][n]["paired"]["raw_final_return"] for o in ("unrelated", "redundant")
           for n in ("15000", "30000", "90000")}
    red = [raw[("redundant", n)]["mean"] for n in ("15000", "30000", "90000")]
    un15 = raw[("unrelated", "15000")]
    dist = {a: [arm[o][n][a]["final_distance"] for o in ("unrelated", "redundant")
                for n in ("15000", "30000", "90000")] for a in ("mlddpg", "ddpg")}
    rf = {a: [arm["unrelated"][n][a]["final_return"] for n in ("15000", "30000", "90000")]
          for a in ("mlddpg", "ddpg")}
    heads = EARLIER["headline_percentages"]
    claims = [
        ("+97 and +61 on o_unrelated at 30K and 90K", ["+97", "+61"],
         [raw[("unrelated", "30000")]["mean"], raw[("unrelated", "90000")]["mean"]]),
        ("+117 to +187 on o_redundant", ["+117", "+187"], [min(red), max(red)]),
        ("at 15K on o_unrelated +60 [-15, +135] includes 0", ["+60", "-15", "+135"],
         [un15["mean"], un15["ci_low"], un15["ci_high"]]),
        ("final tip distance is 0.03-0.07 m, DDPG's 0.17-0.30 m", ["0.03", "0.07", "0.17", "0.30"],
         [min(dist["mlddpg"]), max(dist["mlddpg"]), min(dist["ddpg"]), max(dist["ddpg"])]),
        ("(-0.17/-0.13/-0.10 vs -0.18/-0.21/-0.22;", ["-0.17", "-0.13", "-0.10", "-0.18", "-0.21", "-0.22"],
         rf["mlddpg"] + rf["ddpg"]),
        ("(+51.7% final performance, -18.9% rise, -7.9% settling;", ["+51.7", "-18.9", "-7.9"],
         [heads["unrelated"]["ours"][k] for k in ("final_performance", "rise", "settling")]),
        ("the final performance has (+21.7% against +8.1%)", ["+21.7"],
         [heads["redundant"]["ours"]["final_performance"]]),
        ("the times do not (-24% against", ["-24"], [heads["redundant"]["ours"]["rise"]]),
    ]
    for text, quoted, values in claims:
        assert text in page, f"docs/results/README.md no longer states {text!r}: test the new wording"
        for q, v in zip(quoted, values, strict=True):
            assert _near(q, v), f"{text!r}: {q} against the recorded {v}"
