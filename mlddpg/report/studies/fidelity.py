"""The fidelity study's numbers (studies/fidelity/fidelity_table.py, docs/results/fidelity.md):
each run's raw final return per 1000 control steps and its per-seed speeds, each experiment
minus its defaults seed by seed, the independent ERDs over ERDs then seeds, and what the
exploration data of a plant setting looks like.

The intervals are ``report.stats.interval``'s 95% t-intervals and, across ERDs,
``report.stats.hierarchical_bootstrap`` (docs/method.md#statistics, "Across independent ERDs");
tau_rise and tau_s are the paper's Appendix (``report.metrics.curve_metrics``)."""

from __future__ import annotations

import numpy as np

from mlddpg.common.seeding import numpy_rng
from mlddpg.config.params import ReportConfig
from mlddpg.report.metrics import curve_metrics, final_window, first_reach
from mlddpg.report.stats import hierarchical_bootstrap, interval
from mlddpg.runs.folders import RunData

# raw return levels: the arm's of the SB3 control's table (its do-nothing policy scores about
# -585), the octopus's between its do-nothing -178 and its best policies' -60
LEVELS = {"arm2": (-500, -400, -300, -200), "octopus": (-150, -125, -100, -75)}
BASE = {"arm2": "arm-defaults", "octopus": "octo-defaults"}  # each plant's defaults experiment
# the ablations' own defaults (10 seeds on the arm; the octopus's with both algorithms)
BASE_OF = {"abl-": "abl-defaults", "octo-abl-": "octo-abl-defaults"}
# the per-run numbers an experiment is compared to its defaults on, and their scale (1000:
# thousands of learning steps)
CHANGED = (("raw", 1.0), ("rise", 1000), ("settle", 1000))


def base_of(name: str, plant: str) -> str:
    """The defaults experiment that experiment ``name`` on ``plant`` is compared to ("" none)."""
    return next((b for prefix, b in BASE_OF.items() if name.startswith(prefix)), BASE.get(plant, ""))


def episode_steps(plant: dict) -> int:
    """Control steps per episode: episode_seconds / control_dt where the run's plant names
    them, else the arm's 1000 (at 25 Hz it would be 500)."""
    if "episode_seconds" in plant:
        return round(plant["episode_seconds"] / plant["control_dt"])
    return 1000


def seed_finals(run: RunData, col: str, final_steps: int | None = None) -> np.ndarray:
    """Each seed's mean of curve column ``col`` over the report's final window (the last
    ``final_steps`` learning steps, default ``ReportConfig``'s)."""
    steps = ReportConfig().final_steps if final_steps is None else final_steps
    n = final_window(steps, run.eval_interval)
    return run.curve[col][:, -n:].mean(axis=1)


def run_summary(run: RunData) -> dict:
    """One run's numbers: each seed's raw final return per 1000 control steps (the mean reward
    x 1000, comparable across control rates), the seed-mean curve's worst evaluation on that
    scale, the critic's mean Q over the realised discounted return (mean over seeds of their
    ratio), the first step the seed-mean curve reaches each of ``LEVELS`` (``first_reach``)
    and each seed's own tau_rise and tau_s (the paper's Appendix)."""
    q, g = seed_finals(run, "mean_q"), seed_finals(run, "discounted_return")
    steps = episode_steps(run.spec.get("plant", {}))
    per_seed = [curve_metrics(c, run.eval_interval) for c in run.curve["return"]]
    return {"seeds": run.seeds, "raw": seed_finals(run, "return") * 1000 / steps,
            "worst": float(run.curve["return"].mean(axis=0).min()) * 1000 / steps,
            "q_over_g": float(np.mean(q / g)),
            "reach": [first_reach(run.curve["return"] * 1000 / steps, level, run.eval_interval)
                      for level in LEVELS.get(run.key[0], ())],
            "rise": np.array([m.rise_time for m in per_seed]),
            "settle": np.array([m.settling_time for m in per_seed])}


def change(r: dict, b: dict, key: str, rng, samples: int, scale: float = 1.0) -> dict:
    """The experiment minus the defaults, seed by seed: ``interval`` of (r - b) / ``scale``."""
    return interval((r[key] - b[key]) / scale, rng, samples)


def defaults_change(runs: dict, name: str, key: tuple, algo: str, samples: int = 10000
                    ) -> list[dict] | None:
    """Experiment ``name``'s run (``key``, ``algo``) minus its defaults' (``base_of``) seed by
    seed, one ``change`` per ``CHANGED`` number; None for the defaults themselves, without a
    defaults run or where the seeds differ. ``runs``: experiment -> (key, algo) ->
    ``run_summary``."""
    r, base = runs[name][(key, algo)], base_of(name, key[0])
    b = runs.get(base, {}).get((key, algo))
    if b is None or name == base or r["seeds"] != b["seeds"]:
        return None
    rng = numpy_rng(0, f"fidelity/{name}/{algo}")
    return [change(r, b, k, rng, samples, scale) for k, scale in CHANGED]


def over_erds(groups: list, name: str, samples: int = 10000) -> dict:
    """Per-ERD groups of per-seed values: ``hierarchical_bootstrap`` (ERDs, then seeds), its
    t-interval over the ERD means in ``over_groups``; the stream is named ``name``."""
    return hierarchical_bootstrap(groups, numpy_rng(0, f"fidelity/{name}"), samples)


def erd_names(runs: dict) -> list[str]:
    """The independent-ERD experiments (erd-*), sorted."""
    return sorted(n for n in runs if n.startswith("erd-"))


def erd_raw(runs: dict, erds: list[str]) -> tuple[list, dict]:
    """The ERD experiments' settings (sorted keys) and their raw per-seed values by (ERD,
    key, algo)."""
    keys = sorted({k for n in erds for (k, _) in runs[n]})
    return keys, {(n, k, a): runs[n][(k, a)]["raw"] for n in erds for (k, a) in runs[n]}


def erd_differences(raw: dict, erds: list[str], key: tuple) -> list[np.ndarray]:
    """ML-DDPG minus DDPG seed by seed inside each ERD, on setting ``key``."""
    return [raw[(n, key, "mlddpg")] - raw[(n, key, "ddpg")] for n in erds]


def erd_trend(raw: dict, erds: list[str], keys: list, algo: str, samples: int = 10000
              ) -> list[tuple[int, dict, dict | None]]:
    """Per prefix size of ``algo``: its level over ERDs then seeds, and the change from the
    next smaller prefix (the same learner seed on nested prefixes of one ERD; None for the
    smallest), each ``over_erds``."""
    sizes = sorted({k[2] for k in keys})
    out = []
    for i, size in enumerate(sizes):
        k = next(x for x in keys if x[2] == size)
        level = over_erds([raw[(n, k, algo)] for n in erds], f"erd/{algo}/{size}", samples)
        step = None
        if i:
            small = next(x for x in keys if x[2] == sizes[i - 1])
            step = over_erds([raw[(n, k, algo)] - raw[(n, small, algo)] for n in erds],
                             f"erd/{algo}/{size}-{sizes[i - 1]}", samples)
        out.append((size, level, step))
    return out


def arm_exploration(state: np.ndarray, action: np.ndarray) -> dict:
    """The arm's exploration data: theta_1's spread (state column 0), the share of steps
    beyond 0.5 rad, each action component's std and the actuator limit (1) in units of the
    mean action std (docs/results/fidelity.md, 1)."""
    theta, u = state[:, :2], action
    return {"theta1_std": float(theta[:, 0].std()),
            "theta1_beyond_0.5": float((np.abs(theta[:, 0]) > 0.5).mean()),
            "action_std": [float(s) for s in u.std(0)],
            "limit_in_std": float(1.0 / u.std(0).mean())}


def octopus_exploration(arrays: dict) -> dict:
    """The octopus's exploration data (an ERD's arrays): its episodes' touch share, how near
    each episode comes to the food and the activations. Without a touch r = -2 - D, so the
    distance D is -2 - r on the steps that did not touch (0 on those that did)."""
    ep, reward, u = arrays["episode"], arrays["reward"], arrays["action"]
    touched = np.array([arrays["terminated"][ep == e].any() for e in np.unique(ep)])
    dist = np.where(arrays["terminated"], 0.0, -2.0 - reward)
    nearest = np.array([dist[ep == e].min() for e in np.unique(ep)])
    return {"episodes": int(len(touched)), "touch_share": float(touched.mean()),
            "nearest_median": float(np.median(nearest)),
            "nearest_min": float(nearest.min()),
            "steps_within_1m": float((dist < 1.0).mean()),
            "steps_within_1.5m": float((dist < 1.5).mean()),
            "activation_mean": float(u.mean()), "activation_std": float(u.std()),
            "at_bounds": float(((u <= 0) | (u >= 1)).mean())}
