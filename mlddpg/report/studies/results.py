"""docs/results/README.md's numbers from two reports' metrics.json (studies/results/results_tables.py):
the settings in Table II's order, each setting's cell in the previous report and in the paper's
Table II, and the paper's headline percentages (its Sec. IV-A, docs/method.md#the-papers-results;
the report's ``paper_numbers.headlines``)."""

from __future__ import annotations

from mlddpg.report.paper_numbers import PAPER_TABLE2

ENVS, OBS = ("arm2", "octopus"), ("unrelated", "redundant")
HEADLINE = ("final_performance", "rise", "settling")
HEADLINE_SOURCES = ("ours", "paper_table", "paper_stated")


def settings(m: dict):
    """(env, obs, ERD size, node) of a metrics.json in Table II's order: the arm then the
    octopus, o_unrelated then o_redundant, sizes ascending."""
    for env in ENVS:
        for obs in OBS:
            for size, node in sorted(m.get(env, {}).get(obs, {}).items(), key=lambda kv: int(kv[0])):
                yield env, obs, int(size), node


def previous(before: dict, env: str, obs: str, size: int) -> dict:
    """The same setting's node in the previous report ({} where it had none)."""
    return before.get(env, {}).get(obs, {}).get(str(size), {})


def paper_cells(env: str, obs: str, size: int, algo: str) -> tuple | None:
    """The paper's Table II (tau_rise, tau_s in thousands of steps, R_f) of a setting, or None."""
    return PAPER_TABLE2.get((env, obs, size), {}).get(algo)


def headline_rows(now: dict) -> list[tuple[str, str, list]]:
    """(obs, number, [ours, the paper's Table II by the same formula, the paper's statement])
    of each headline percentage (None where a source gives none)."""
    return [(obs, name, [h[k][name] for k in HEADLINE_SOURCES])
            for obs, h in now.get("headline_percentages", {}).items() for name in HEADLINE]
