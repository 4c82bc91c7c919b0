"""The report's learners study: every learner under every layer 1, paired seed by seed.

For every (env, obs, size) with a run of a learner beyond DDPG (``RunData.algo``
"ALGO[:OBJECTIVE][/aux]+LEARNER", ``config.algorithms.run_algo``): each run's raw final return,
and its paired differences (``report.stats.paired``: 95% t-intervals on the per-seed differences)
to the paper's ML-DDPG (the ddpg learner on the frozen predictive layer, run key ``mlddpg``) and to
the same learner's end-to-end run (``ddpg`` or ``ddpg+LEARNER``). Every run of a key learns from
the same ERD prefix, so no interval carries the variation from one data set to another.
"""

from __future__ import annotations

from mlddpg.config.algorithms import ALGORITHMS, AUX, OBJECTIVE_NAMES
from mlddpg.config.learners import LEARNERS
from mlddpg.config.params import ReportConfig
from mlddpg.report.figures import size_label
from mlddpg.report.stats import interval_cell, method_cell, paired, raw_cell

PAPER = "mlddpg"   # the paper's ML-DDPG: ddpg learner, predictive layer, frozen


def learner_of(algo: str) -> str:
    """The learner of a run key ("ddpg" where the key names none)."""
    return algo.partition("+")[2] or "ddpg"


def end_to_end(algo: str) -> str:
    """The run key of the same learner learning layer 1 end to end."""
    name = learner_of(algo)
    return "ddpg" if name == "ddpg" else f"ddpg+{name}"


def _layer1(algo: str) -> str:
    """The cell's layer 1 in words: "end to end", "OBJECTIVE, frozen", "OBJECTIVE, auxiliary",
    "random, frozen"."""
    base = algo.partition("+")[0]
    aux = base.endswith(AUX)
    name, _, objective = base.removesuffix(AUX).partition(":")
    kind = ALGORITHMS[name].layer1 if name in ALGORITHMS else name
    if aux:
        return f"{objective}, auxiliary"
    if kind == "learned":
        return "end to end"
    return "random, frozen" if kind == "random" else f"{objective or OBJECTIVE_NAMES[0]}, frozen"


def _studied(algos: dict) -> bool:
    return any(learner_of(a) != "ddpg" for a in algos)


def pairs(table: dict, cfg: ReportConfig) -> dict:
    """(key, algo) -> {"vs_paper": paired, "vs_end_to_end": paired} (either None where its
    partner did not run; none against itself)."""
    out = {}
    for key, entry in table.items():
        algos = entry["algos"]
        if not _studied(algos):
            continue
        for algo in sorted(algos, key=_order):
            out[(key, algo)] = {
                "vs_paper": None if algo == PAPER else paired(algos, cfg, key, (PAPER, algo)),
                "vs_end_to_end": None if algo == end_to_end(algo)
                else paired(algos, cfg, key, (end_to_end(algo), algo))}
    return out


def _order(algo: str) -> tuple:
    """Learner, then end to end, the frozen predictive layer, other frozen layers, auxiliary."""
    base, name = algo.partition("+")[0], learner_of(algo)
    first = base.split(":")[0]
    return (list(LEARNERS).index(name) if name in LEARNERS else len(LEARNERS), base.endswith(AUX),
            list(ALGORITHMS).index(first) if first in ALGORITHMS else len(ALGORITHMS), ":" in base, base)


def section(table: dict, found: dict) -> list[str]:
    """The markdown of the study's pairs (``pairs``)."""
    if not found:
        return []
    lines = ["", "## Learners under each layer 1, paired on the same ERD and seeds", "",
             "Raw final return (mean +- sample std over seeds) of each learner under each layer 1, "
             "and the mean of its per-seed differences (positive = this cell better) to the "
             "paper's ML-DDPG (DDPG on the frozen predictive layer) and to the same learner "
             "learning layer 1 end to end, each a 95% t-interval over the seeds both ran (n and "
             "method beside it; the values below n = 3).", "",
             "| env | obs | ERD | learner | layer 1 | raw R | minus the paper's ML-DDPG | n, interval "
             "| minus the learner's end-to-end | n, interval |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for (key, algo), p in found.items():
        n = table[key]["algos"][algo]
        vp = p["vs_paper"] and p["vs_paper"]["raw_final_return"]
        ve = p["vs_end_to_end"] and p["vs_end_to_end"]["raw_final_return"]
        name = learner_of(algo)
        lines.append(f"| {key[0]} | {key[1]} | {size_label(key[2])} | "
                     f"{LEARNERS[name].label if name in LEARNERS else name} | {_layer1(algo)} | "
                     f"{raw_cell(n)} | {interval_cell(vp)} | {method_cell(vp)} | {interval_cell(ve)} | "
                     f"{method_cell(ve)} |")
    return lines


def metrics(found: dict) -> dict:
    """metrics.json's ``study``: env -> obs -> size -> run key -> the two pairs."""
    out: dict = {}
    for (key, algo), p in found.items():
        node = out.setdefault(key[0], {}).setdefault(key[1], {}).setdefault(str(key[2]), {})
        node[algo] = p
    return out
