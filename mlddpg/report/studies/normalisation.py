"""The decisive comparison's numbers (studies/fidelity/normalisation_table.py,
docs/results/fidelity.md, the endpoints of docs/method.md#endpoints): ML-DDPG as published
minus (a) the paper's DDPG and minus (b) DDPG with a fixed input standardisation, seed by seed
on the same ERD prefix, on eight arm settings.

Co-primary: the raw final return's paired differences, one Holm family per baseline
(``report.families.family``). Secondary (uncorrected): the seed-averaged curve's tau_rise and
R_f (Table II's cells) and their per-seed counterparts, and the final tip distance, each as the
same two paired differences with a 95% t-interval; the ERDs of 30K o_unrelated together
(``report.stats.hierarchical_bootstrap``); the rliable aggregate on the rectangular ERD-0 set.
"""

from __future__ import annotations

import numpy as np

from mlddpg.common.seeding import numpy_rng
from mlddpg.report import aggregate as agg
from mlddpg.report.families import family
from mlddpg.report.stats import RunNumbers, hierarchical_bootstrap, interval

ML = "mlddpg"
BASELINES = {"a": "ddpg", "b": "ddpg-fixed"}   # the endpoints' (a) and (b)
VARIANTS = (ML, *BASELINES.values())
LABELS = {ML: "ML-DDPG as published", "ddpg": "(a) the paper's DDPG",
          "ddpg-fixed": "(b) DDPG, fixed input standardisation"}
# a setting: (ERD seed, obs, prefix size); the eight of the endpoints
SETTINGS = tuple((0, o, n) for o in ("unrelated", "redundant") for n in (15000, 30000, 90000)) \
    + ((1, "unrelated", 30000), (2, "unrelated", 30000))
SECONDARY = (("raw_final_return", 1.0), ("seed_rise_time", 1000), ("seed_final_return", 1.0),
             ("final_distance", 1.0))


def setting_name(s: tuple) -> str:
    """``ERD e obs size``: "ERD 0 unrelated 30K"."""
    return f"ERD {s[0]} {s[1]} {s[2] // 1000}K"


def per_seed(numbers: RunNumbers) -> dict[str, np.ndarray]:
    """One run's per-seed values from ``report.stats.run_numbers``: raw final return, the
    per-seed tau_rise and R_f, the final tip distance; keyed by the ``SECONDARY`` names."""
    return {"raw_final_return": np.array(numbers.per_seed["raw_final_return"]),
            "seed_rise_time": np.array(numbers.seed_rise_time["values"]),
            "seed_final_return": np.array(numbers.per_seed["final_return"]),
            "final_distance": np.array(numbers.per_seed["final_distance"])}


def differences(cells: dict, name: str) -> dict[str, dict[str, np.ndarray]]:
    """ML-DDPG minus each baseline (``BASELINES``' letters) of value ``name``, per setting that
    has both; ``cells``: setting -> variant -> {"seeds", "values": ``per_seed``}. Seeds must
    match (the same learner seeds on the same prefix)."""
    out: dict = {k: {} for k in BASELINES}
    for s, runs in cells.items():
        for letter, base in BASELINES.items():
            if ML in runs and base in runs:
                if runs[ML]["seeds"] != runs[base]["seeds"]:
                    raise ValueError(f"{setting_name(s)}: {ML} and {base} ran different seeds")
                out[letter][s] = runs[ML]["values"][name] - runs[base]["values"][name]
    return out


def primary(cells: dict) -> dict:
    """The two co-primary families: per baseline letter, ``family`` of the raw final return's
    paired differences over the settings that have both sides."""
    diffs = differences(cells, "raw_final_return")
    return {letter: family({setting_name(s): d for s, d in by.items()})
            for letter, by in diffs.items() if by}


def secondary(cells: dict, tables: dict) -> dict:
    """Per baseline letter and setting: the per-seed paired differences' ``interval`` of every
    ``SECONDARY`` value (scaled: tau_rise in thousands of steps), and the difference of the
    seed-averaged curves' tau_rise [1000 steps] and R_f (``tables``: setting -> variant ->
    (tau_rise, tau_s, R_f), Table II's cells)."""
    out: dict = {}
    for name, scale in SECONDARY:
        for letter, by in differences(cells, name).items():
            for s, d in by.items():
                out.setdefault(letter, {}).setdefault(setting_name(s), {})[name] = interval(d / scale)
    for letter, base in BASELINES.items():
        for s, t in tables.items():
            if ML in t and base in t and setting_name(s) in out.get(letter, {}):
                node = out[letter][setting_name(s)]
                node["rise_time_of_means"] = (t[ML][0] - t[base][0]) / 1000
                node["final_return_of_means"] = t[ML][2] - t[base][2]
    return out


def over_erds(cells: dict, samples: int = 10000) -> dict:
    """The 30K o_unrelated setting's ERDs together, per baseline letter: the per-ERD groups of
    paired raw-return differences through ``hierarchical_bootstrap`` (its t-interval over the
    ERD means beside it)."""
    diffs = differences(cells, "raw_final_return")
    out = {}
    for letter, by in diffs.items():
        groups = [by[s] for s in sorted(by) if s[1:] == ("unrelated", 30000)]
        if len(groups) >= 2:
            out[letter] = hierarchical_bootstrap(groups, numpy_rng(0, f"normalisation/erds/{letter}"),
                                                 samples)
    return out


def rectangular(cells: dict, zero: float, high: float = 0.0) -> tuple[list, dict] | None:
    """The ERD-0 settings every variant ran, with the same seeds: their names and each
    variant's normalised raw final returns (seeds x settings), ``(R - zero) / (high - zero)``."""
    keys = [s for s in SETTINGS if s[0] == 0 and s in cells and set(VARIANTS) <= set(cells[s])]
    if not keys or len({tuple(cells[s][v]["seeds"]) for s in keys for v in VARIANTS}) != 1:
        return None
    mats = {v: np.stack([agg.normalised(cells[s][v]["values"]["raw_final_return"], zero, high)
                         for s in keys], axis=1) for v in VARIANTS}
    return [setting_name(s) for s in keys], mats


def aggregates(cells: dict, zero: float, samples: int = 2000, high: float = 0.0) -> dict | str | None:
    """rliable's IQM and probability of improvement of ML-DDPG over each baseline on
    ``rectangular``'s set, scores normalised between ``zero`` and ``high`` (the arm's
    ``report.references``); ``agg.MISSING`` without rliable; None without a rectangular set."""
    rect = rectangular(cells, zero, high)
    if rect is None:
        return None
    names, mats = rect
    out: dict = {"settings": names, "zero_action_return": zero, "upper_reference": high}
    for letter, base in BASELINES.items():
        got = agg.aggregate(mats[ML], mats[base], numpy_rng(0, f"normalisation/aggregate/{letter}"),
                            samples, names=(ML, base))
        if got is None:
            return agg.MISSING
        out[letter] = got
    return out


def counts(fams: dict) -> dict:
    """Per baseline letter of ``primary``'s families: the range of the mean differences over
    the settings, and how many are positive and negative after Holm (of how many)."""
    out = {}
    for letter, fam in fams.items():
        means = [m["mean"] for m in fam["members"].values()]
        out[letter] = {"low": min(means), "high": max(means), "m": fam["m"],
                       "positive": sum(m["rejected"] and m["mean"] > 0 for m in fam["members"].values()),
                       "negative": sum(m["rejected"] and m["mean"] < 0 for m in fam["members"].values())}
    return out


def _signed_range(c: dict) -> str:
    return f"{c['low']:+.1f} to {c['high']:+.1f}"


def _verdict(c: dict) -> str:
    if not c["positive"] and not c["negative"]:
        return f"distinguished from 0 after Holm's correction in none of the {c['m']} settings"
    parts = [f"positive after Holm's correction in {c['positive']} of {c['m']} settings"]
    if c["negative"]:
        parts.append(f"negative in {c['negative']}")
    return ", ".join(parts)


def headline_sentence(fams: dict) -> str:
    """The decisive comparison in one sentence, from ``primary``'s families (README.md and
    docs/results/README.md state it verbatim; tests/test_results_claims.py checks it)."""
    c = counts(fams)
    return (f"ML-DDPG as published minus the paper's DDPG is {_signed_range(c['a'])} in raw final "
            f"return, {_verdict(c['a'])}; minus DDPG with a fixed input standardisation it is "
            f"{_signed_range(c['b'])}, {_verdict(c['b'])}.")


WHY = {"why-bn-affine": "scale and shift not learned (network.bn_affine: false)",
       "why-bn-actor-loss": "the critic's running statistics in the actor's loss "
                            "(network.bn_actor_loss: running)",
       "why-bn-momentum": "running statistics 10x slower (network.bn_momentum: 0.001)",
       "why-bn-target": "the targets normalise with each batch (network.bn_target: batch)"}
WHY_SETTING = (0, "unrelated", 30000)


def why(cells: dict, changed: dict[str, dict]) -> dict:
    """Each one-change DDPG run (``changed``: experiment -> {"seeds", "values"}) on
    ``WHY_SETTING`` against the paper's DDPG there (the change's effect) and against the fixed
    standardisation (the gap left), raw final return seed by seed, ``interval`` each; beside
    them the whole gap, fixed minus the paper's DDPG."""
    base = cells.get(WHY_SETTING, {})
    if "ddpg" not in base:
        return {}
    a, b = base["ddpg"], base.get("ddpg-fixed")
    raw = lambda r: r["values"]["raw_final_return"]  # noqa: E731
    out: dict = {"gap": None if b is None else interval(raw(b) - raw(a))}
    for name, r in changed.items():
        if r["seeds"] != a["seeds"]:
            raise ValueError(f"{name}: seeds {r['seeds']}, the defaults' {a['seeds']}")
        out[name] = {"effect": interval(raw(r) - raw(a)),
                     "left": None if b is None else interval(raw(b) - raw(r)),
                     "level": interval(raw(r))}
    return out
