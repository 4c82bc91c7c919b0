"""The report's fitted-Q-evaluation section: every fqe.json (`mlddpg fqe`, format ``mlddpg-fqe``)
in ``report.fqe``'s sub-folders and in the reported run folders. For a run trained with
evaluation off (data that name no env) it is the only judgement of its policies there is.

Every value shown is FQE's discounted value of the data's episode starts, never Table II's
undiscounted return; the truth beside it is the same discounted quantity, measured by rollouts.
"""

from __future__ import annotations

import json
from pathlib import Path

from mlddpg.common.errors import DataError
from mlddpg.evaluate.fqe_format import FQE_FORMAT, unconverged
from mlddpg.report.stats import interval, interval_cell
from mlddpg.report.stats import number_cell as _fmt
from mlddpg.runs import layout
from mlddpg.runs.folders import RunData


def load(folder: str | Path | None, runs: list[RunData]) -> list[dict]:
    """The fqe.json files of ``folder``/*/ and of each run folder, each once, by run path."""
    files = sorted(Path(folder).glob("*/fqe.json")) if folder and Path(folder).is_dir() else []
    files += [r.path / layout.FQE for r in runs if (r.path / layout.FQE).is_file()]
    out: dict[str, dict] = {}
    for f in files:
        try:
            doc = json.loads(f.read_text())
        except (OSError, ValueError) as exc:
            raise DataError(f"{f}: unreadable JSON ({exc})") from None
        if not isinstance(doc, dict) or doc.get("format") != FQE_FORMAT:
            raise DataError(f"{f}: not an `mlddpg fqe` result")
        out.setdefault(str(Path(doc["run"])), doc | {"file": str(f)})
    return [out[k] for k in sorted(out)]


def _interval(score: dict | None) -> str:
    if score is None or score.get("value") is None:
        return "undefined"
    return f"{_fmt(score['value'], 3)} [{_fmt(score['ci_low'], 3)}, {_fmt(score['ci_high'], 3)}]"


def regret_over_seeds(doc: dict) -> dict | None:
    """regret@1 within each seed, over that seed's policies (its best true value minus the true
    value of the policy FQE ranks first among them), and ``interval`` of those over the seeds
    (a t-interval, n = seeds): the seeds are the independent units, where the percentile
    bootstrap over members resamples snapshots of one learning history and a max. None
    without a truth."""
    regrets = []
    for k in range(len(doc["seeds"])):
        cells = [p["seeds"][k] for p in doc["policies"]]
        if any(c.get("truth") is None for c in cells):
            return None
        best = max(range(len(cells)), key=lambda i: cells[i]["value"])
        regrets.append(max(c["truth"] for c in cells) - cells[best]["truth"])
    return interval(regrets)


def _row(doc: dict, unevaluated: set[str]) -> str:
    last = doc["policies"][-1]
    cmp = doc.get("comparison") or {}
    members = cmp.get("members", "-")
    truth = "no plant to run" if last["truth_mean"] is None else _fmt(last["truth_mean"], 2)
    evaluated = "no (FQE only)" if str(Path(doc["run"])) in unevaluated else "yes"
    return (f"| {doc['run']} | {doc['env']} | {doc['obs_type']} | {doc['algo']} | "
            f"{len(doc['policies'])} x {len(doc['seeds'])} | {_fmt(last['value_mean'], 2)} | {truth} | "
            f"{_interval(cmp.get('spearman'))} | {_fmt((cmp.get('regret_at_1') or {}).get('value'), 3)} | "
            f"{interval_cell(regret_over_seeds(doc), digits=3, signed=False)} | "
            f"{_interval(cmp.get('mean_abs_error'))} | {members} | {evaluated} |")


def section(docs: list[dict], unevaluated_runs: list[RunData]) -> list[str]:
    """Markdown lines (none without fqe.json files and runs without evaluation)."""
    unevaluated = {str(r.path) for r in unevaluated_runs}
    lines = []
    missing = sorted(p for p in unevaluated if p not in {str(Path(d["run"])) for d in docs})
    if missing:
        lines += ["", "Trained with evaluation off and not judged by `mlddpg fqe RUN` either: "
                  + ", ".join(missing) + "."]
    if not docs:
        return lines
    warnings = [f"- {w}." for w in map(unconverged, docs) if w]
    return lines + [
        "", "## Fitted Q evaluation (`mlddpg fqe`)", "",
        "Discounted value of the data's episode starts, J = mean over episode starts of "
        "Q(o, pi(o)) with Q fitted to the data (not Table II's undiscounted return). Final: the "
        "run's last policy, mean over seeds. Beside it, where the plant runs, the same discounted "
        "quantity measured by rollouts from the training reset, and FQE's ranking of every "
        "policy x seed (snapshots and final) against it: Spearman rank correlation and mean "
        "absolute error, each with a 95% percentile bootstrap interval over members (n = "
        "members); regret@1 (the best true value minus that of FQE's pick) over all members, "
        "without an interval (a max over members), and within each seed with a 95% t-interval "
        "over the seeds.", "",
        "| run | env | obs | algo | policies x seeds | final: FQE | final: truth | Spearman | "
        "regret@1 | regret@1 per seed | mean abs error | n | evaluated |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
        *(_row(d, unevaluated) for d in docs)] + (["", *warnings] if warnings else [])


def metrics(docs: list[dict]) -> dict:
    """metrics.json's ``fqe``: per run, the final policy's estimate and the comparison."""
    return {d["run"]: {"final_value": d["policies"][-1]["value_mean"],
                       "final_truth": d["policies"][-1]["truth_mean"],
                       "comparison": d.get("comparison"),
                       "regret_at_1_over_seeds": regret_over_seeds(d),
                       "converged": d.get("converged")} for d in docs}
