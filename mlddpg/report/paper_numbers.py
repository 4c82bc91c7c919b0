"""The paper's numbers the report sets ours beside: its Table II (2-link arm) and its headline
percentages (Sec. IV-A), and the formula that computes those percentages from Table II-like
cells (docs/method.md#the-papers-results), for ours, for the paper's Table II and as stated."""

from __future__ import annotations

import numpy as np

from mlddpg.config.algorithms import PAIRED

# The paper's Table II (2-link arm): (tau_rise [1000 steps], tau_s [1000 steps], R_f)
PAPER_TABLE2 = {
    ("arm2", "unrelated", 15000): {"ddpg": (3.0, 3.2, -0.22), "mlddpg": (2.0, 3.5, -0.18)},
    ("arm2", "unrelated", 30000): {"ddpg": (3.0, 8.6, -0.24), "mlddpg": (2.8, 3.8, -0.16)},
    ("arm2", "unrelated", 90000): {"ddpg": (3.4, 3.7, -0.19), "mlddpg": (1.9, 2.6, -0.13)},
    ("arm2", "redundant", 15000): {"ddpg": (2.5, 11.6, -0.26), "mlddpg": (3.7, 17.2, -0.28)},
    ("arm2", "redundant", 30000): {"ddpg": (4.8, 5.1, -0.21), "mlddpg": (1.9, 2.5, -0.18)},
    ("arm2", "redundant", 90000): {"ddpg": (5.9, 6.2, -0.19), "mlddpg": (11.3, 12.2, -0.15)},
}



# The paper's headline percentages (Sec. IV-A), per obs: (final performance, rise, settling)
PAPER_HEADLINE = {"unrelated": (37.8, -29.0, -36.2), "redundant": (8.1, 28.7, 39.0)}
PAPER_SIZES = (15000, 30000, 90000)


def headline(cells: dict) -> dict:
    """The paper's Sec. IV-A percentages from Table II-like cells {(size, algo): (tau_rise, tau_s,
    R_f)} of one obs, as docs/method.md infers them: ratios of the means over the ERD sizes,
    final performance mean R_f(DDPG) / mean R_f(ML-DDPG) - 1 (R_f < 0: positive = ML-DDPG
    better), rise and settling mean(ML-DDPG) / mean(DDPG) - 1 (negative = ML-DDPG faster), in %."""
    mean = lambda algo, i: float(np.mean([cells[(s, algo)][i] for s in PAPER_SIZES]))  # noqa: E731
    pct = lambda a, b: None if b == 0 else 100 * (a / b - 1)  # noqa: E731
    return {"final_performance": pct(mean("ddpg", 2), mean("mlddpg", 2)),
            "rise": pct(mean("mlddpg", 0), mean("ddpg", 0)),
            "settling": pct(mean("mlddpg", 1), mean("ddpg", 1))}


def headlines(table: dict) -> dict:
    """Per arm obs with all three of the paper's ERD sizes and both algorithms: the headline
    percentages of ours, of the paper's Table II through the same formula, and as the paper
    states them."""
    out = {}
    for obs, stated in PAPER_HEADLINE.items():
        keys = [("arm2", obs, s) for s in PAPER_SIZES]
        if not all(k in table and {"ddpg", "mlddpg"} <= set(table[k]["algos"]) for k in keys):
            continue
        ours = {(k[2], a): tuple(getattr(table[k]["algos"][a], m) for m in ("rise_time", "settling_time",
                                                                             "final_return"))
                for k in keys for a in PAIRED}
        paper = {(k[2], a): PAPER_TABLE2[k][a] for k in keys for a in PAIRED}
        out[obs] = {"ours": headline(ours), "paper_table": headline(paper),
                    "paper_stated": dict(zip(("final_performance", "rise", "settling"), stated))}
    return out


def _pct(v: float | None) -> str:
    return "-" if v is None else f"{v:+.1f}%"


def headline_section(heads: dict) -> list[str]:
    if not heads:
        return []
    lines = ["", "## The paper's headline percentages (Sec. IV-A)", "",
             "ML-DDPG against DDPG on the 2-link arm as ratios of the means over the three ERD "
             "sizes: final performance mean R_f(DDPG) / mean R_f(ML-DDPG) - 1 (positive = ML-DDPG "
             "better), rise and settling time mean(ML-DDPG) / mean(DDPG) - 1 (negative = ML-DDPG "
             "faster); ours from Table II's cells, the paper's Table II through the same formula, and "
             "the percentages the paper states.", "",
             "| obs | number | ours | the paper's Table II | the paper states |",
             "| --- | --- | --- | --- | --- |"]
    for obs, h in heads.items():
        for name in ("final_performance", "rise", "settling"):
            cells = [_pct(h[k][name]) for k in ("ours", "paper_table", "paper_stated")]
            lines.append(f"| {obs} | {name.replace('_', ' ')} | " + " | ".join(cells) + " |")
    return lines
