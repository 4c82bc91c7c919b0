"""The report's online section: online DDPG against online ML-DDPG, and each online run against
offline learning on its own final data, all seed by seed.

An online run (`mlddpg train --online`) collects while it learns; a replay run (`mlddpg train
--replay RUN`) learns offline, seed k on the data that RUN's seed k collected, with RUN's action
scaling. Pairing a replay with its online run separates what the data give from what learning
while collecting gives. The numbers are those of the offline table (``report.stats.run_numbers``, the
paper's Appendix metrics beside ours) and the intervals the same t-intervals over seeds.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from mlddpg.common.errors import DataError
from mlddpg.config.algorithms import label
from mlddpg.config.params import ReportConfig
from mlddpg.report.stats import interval_cell, method_cell, number_cell, paired, raw_cell, run_numbers
from mlddpg.runs.folders import RunData

# (baseline, compared): the mean of compared minus baseline, seed by seed
# (a replay of online DDPG and one of online ML-DDPG learn from different data: not a pair)
PAIRS = (("online/ddpg", "online/mlddpg"), ("replay/ddpg", "online/ddpg"),
         ("replay/mlddpg", "online/mlddpg"))


def _name(r: RunData) -> str:
    return f"{r.mode}/{r.algo}"


def _describe(name: str) -> str:
    mode, algo = name.split("/", 1)
    return f"{label(algo)} {'online' if mode == 'online' else 'offline on its online data'}"


def _replays_match(runs: dict[str, RunData], a: str, b: str) -> bool:
    """A replay (always the baseline of its pair) pairs with an online run only if it learned
    from that run's data: the run folder it names has the online run's name (the report may
    read the folders from elsewhere than where they were written; equal data per seed is
    already part of the setting)."""
    if not a.startswith("replay/"):
        return True
    return Path(runs[a].spec["online"]["replay_of"]).name == runs[b].path.name


# train settings that change nothing a run learns
_NOT_LEARNING = {"eval_workers", "threads", "engine", "checkpoint_interval"}


def _setting(r: RunData) -> tuple:
    """What makes runs comparable: plant, observations, learning steps, the data per seed at
    the end and the learning hyperparameters (so runs of other lengths, warm-ups or settings
    are reported apart)."""
    train = tuple(sorted((k, str(v)) for k, v in r.spec.get("train", {}).items()
                         if k not in _NOT_LEARNING))
    return r.key[0], r.key[1], int(r.spec.get("steps", 0)), _data_size(r), train


def table(runs: list[RunData], zero: dict, cfg: ReportConfig) -> dict:
    """Per setting (``_setting``): each run's numbers by "mode/algo" and the paired
    differences of PAIRS."""
    out: dict = {}
    order = sorted(runs, key=lambda r: (r.key[0], r.key[1] != "unrelated", _setting(r)[2:], r.mode,
                                        r.algo))
    for r in order:
        entry = out.setdefault(_setting(r), {"runs": {}, "numbers": {}, "paired": {}})
        if _name(r) in entry["runs"]:
            raise DataError(f"{r.path}: a second {_name(r)} run of the same setting as "
                            f"{entry['runs'][_name(r)].path}; report them apart")
        entry["runs"][_name(r)] = r
        entry["numbers"][_name(r)] = dataclasses.replace(run_numbers(r, zero[r.key[0]][0], cfg),
                                                         data_per_seed=_data_size(r))
    for key, entry in out.items():
        for a, b in PAIRS:
            if a in entry["runs"] and b in entry["runs"] and _replays_match(entry["runs"], a, b):
                # alike by construction: one setting (``_setting``), a replay of its own run
                p = paired(entry["numbers"], cfg, (*key[:4], "online"), (a, b), alike=False)
                if p is not None:
                    entry["paired"][f"{b} - {a}"] = p
    return out


def _data_size(r: RunData) -> int:
    """Transitions per seed at the end: a replay learns from them all; an online run starts
    from its warm-up (or given ERD) and adds one per learning step."""
    return int(r.spec["size"]) + (int(r.spec.get("steps", 0)) if r.mode == "online" else 0)


def section(tab: dict, cfg: ReportConfig, figures: list[str]) -> list[str]:
    if not tab:
        return []
    lines = ["", "## Online learning (`mlddpg train --online`, `--replay`)", "",
             "Online runs collect while they learn (one environment step per seed per learning "
             "step, the actor's action plus OU exploration noise); \"offline on its online data\" "
             "learns offline, seed k on the data the online run's seed k collected, scaled as that "
             f"run. Final window: the last {cfg.final_steps} steps; times in thousands of steps.", "",
             "| env | obs | run | seeds | data per seed | tau_rise | tau_s | R_f | raw R | "
             "tip distance [m] | overestimation |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    fmt, notes = number_cell, _notes(tab)
    for key, entry in tab.items():
        for name, n in entry["numbers"].items():
            lines.append(f"| {key[0]} | {key[1]} | {_describe(name)}{notes[key]} | {n.n_seeds} | "
                         f"{n.data_per_seed:,} | {fmt(n.rise_time / 1000, 1)} | "
                         f"{fmt(n.settling_time / 1000, 1)} | {fmt(n.final_return)} | "
                         f"{raw_cell(n)} | "
                         f"{fmt(n.final_distance, 3)} | {n.overestimation:.1f} |")
    lines += ["", "Paired by seed: mean difference and its 95% t-interval over seeds, n and method "
              "beside it, the values below n = 3 (positive return = the first named better; "
              "negative distance = closer); raw R is mean +- sample std.", "",
              "| env | obs | comparison | n, interval | raw final return | normalised R_f | "
              "final tip distance |",
              "| --- | --- | --- | --- | --- | --- | --- |"]
    c = interval_cell
    for key, entry in tab.items():
        for what, p in entry["paired"].items():
            b, a = what.split(" - ")
            lines.append(f"| {key[0]} | {key[1]} | {_describe(b)} minus {_describe(a)}{notes[key]} | "
                         f"{method_cell(p['raw_final_return'])} | {c(p['raw_final_return'])} | "
                         f"{c(p['final_return'])} | {c(p['final_distance'])} |")
    return lines + [""] + [f"![{f}]({f})" for f in figures]


def _labels(tab: dict) -> dict[tuple, str]:
    """Each setting's name where its env and obs have several (steps, data per seed and the
    learning hyperparameters in which they differ), else ""."""
    out = {}
    for key in tab:
        group = [k for k in tab if k[:2] == key[:2]]
        differ = {k for g in group for k, v in g[4] if (k, v) not in key[4]}
        out[key] = "" if len(group) == 1 else ", ".join(
            [f"{key[2]} steps", f"{key[3]} per seed"] + [f"{k} {v}" for k, v in key[4] if k in differ])
    return out


def _notes(tab: dict) -> dict[tuple, str]:
    """" (<setting>)" after a run's name where its env and obs have several settings."""
    return {k: f" ({v})" if v else "" for k, v in _labels(tab).items()}


def metrics(tab: dict) -> dict:
    """metrics.json's "online" entry: env -> obs (-> the setting's name when an env and obs
    have several) -> numbers by run and the paired differences."""
    out: dict = {}
    labels = _labels(tab)
    for key, entry in tab.items():
        node = out.setdefault(key[0], {}).setdefault(key[1], {})
        if labels[key]:
            node = node.setdefault(labels[key], {})
        for name, n in entry["numbers"].items():
            node[name] = n.as_json()
        node["paired"] = entry["paired"]
    return out
