"""`mlddpg eval`: each seed's final policy on the evaluation reference, recorded.

It writes eval.json, Fig. 4 and the recording's PNG (``evaluate.figures``) and the Rerun
recording (``evaluate.recording``); the plant is the one the run learned on, as its policy.pt records it.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mlddpg.common.atomic import write_text
from mlddpg.common.errors import UserError
from mlddpg.common.folder_lock import hold
from mlddpg.common.threads import setup_threads
from mlddpg.config.params import Params
from mlddpg.envs.make import plant_config, with_plant
from mlddpg.evaluate import figures, recording
from mlddpg.evaluate.rollout import Evaluator, Rollout, zero_action_return
from mlddpg.learn.policy_file import PolicyFile, load_policy
from mlddpg.runs import layout
from mlddpg.runs.curve import CURVE_COLUMNS


@dataclass
class Policy(PolicyFile):
    """A run's final policy file with the run's params: the plant exactly as it learned on."""

    params: Params | None = None

    def evaluator(self, warmup: int = 0) -> Evaluator:
        return Evaluator(self.spec.env, self.params, self.spec.obs_type, self.seeds,
                         self.action_mean, self.action_std, warmup=warmup)


def policy_on_plant(run_dir: str | Path, params: Params) -> Policy:
    """A run's final policy with ``params``' plant replaced by the one the run learned on (the
    evaluation's own keys stay those of ``params``: ``envs.make.with_plant``, the one merge)."""
    f = load_policy(run_dir)
    if str(f.plant.get("id", "")).startswith("minari:"):
        raise UserError(f"{run_dir}: trained on a Minari dataset that names no env; nothing to "
                        "evaluate on (import it with `mlddpg collect --minari ID --eval-env ENV`)")
    fields = {k.name: getattr(f, k.name) for k in dataclasses.fields(f)}
    return Policy(**fields, params=with_plant(params, f.spec.env, f.plant))


def episode_numbers(roll: Rollout, seeds: Sequence[int], gamma: float, bound: float) -> list[dict]:
    """Per-seed numbers of one evaluation (the eval JSON): each a mean over the seed's episodes."""
    out, e, w = [], roll.episodes, roll.warmup
    rows, lengths = roll.episode_summary(gamma, bound), roll.lengths()
    for k, seed in enumerate(seeds):
        mine = range(k * e, (k + 1) * e)
        cells = {c: (None if np.isnan(v) else float(v))
                 for c, v in zip(CURVE_COLUMNS, rows[list(mine)].mean(axis=0))}
        per = [(int(lengths[i]), roll.reward[i, w:lengths[i]], roll.distance[i, :lengths[i]],
                roll.action[i, w:lengths[i]]) for i in mine]
        out.append({"seed": int(seed), "episodes": e, "steps": _mean_steps([n for n, *_ in per]),
                    **cells,
                    "terminated": bool(roll.terminated[list(mine)].any()) if roll.terminated is not None
                    else False,
                    "ended_in_warmup": any(n <= w for n, *_ in per),
                    "policy_return": float(np.mean([r.sum() for _, r, _, _ in per])),
                    "mean_distance": _nan_none(np.mean([d.mean() for _, _, d, _ in per])),
                    "max_abs_action": float(max((np.abs(a).max() if a.size else 0.0)
                                                for *_, a in per))})
    return out


def _mean_steps(lengths: list[int]) -> int | float:
    return lengths[0] if len(set(lengths)) == 1 else float(np.mean(lengths))


def _nan_none(v: float) -> float | None:
    return None if np.isnan(v) else float(v)


def _generalisation(policy: Policy, gamma: float, bound: float) -> tuple[dict, Rollout] | None:
    """The octopus's generalisation test (the paper's octopus results): random excitation
    first, then the policy."""
    warmup = getattr(plant_config(policy.params, policy.spec.env), "random_actions", 0)
    if not warmup:
        return None
    roll = policy.evaluator(warmup).rollout(policy.actor, policy.critic, features=True)
    return {"random_actions": warmup, "seeds": episode_numbers(roll, policy.seeds, gamma, bound)}, roll


def evaluate_run(run_dir: str | Path, params: Params, out: str | Path | None = None,
                 rrd: str | Path | None = None, record: bool = True) -> dict:
    """`mlddpg eval`: roll out every seed's final policy once on the evaluation reference;
    write ``eval.json`` and the Fig. 4 PNG into ``out`` (default the run folder) and the
    Rerun recording to ``rrd`` (default ``out/eval.rrd``) with its time series as a PNG beside
    it (``eval.png``: read without a display), holding the run folder's lock and
    the output folder's (one writer each). Returns the JSON content."""
    run_dir = Path(run_dir)
    out = Path(out) if out is not None else run_dir
    setup_threads(params.eval.threads)
    if not (run_dir / layout.POLICY).is_file():
        policy_on_plant(run_dir, params)  # says what is missing, before any folder is made
    with contextlib.ExitStack() as held:
        held.enter_context(hold(run_dir, "eval"))
        held.enter_context(hold(out, "eval"))
        return _evaluate(run_dir, params, out, rrd, record)


def _evaluate(run_dir: Path, params: Params, out: Path, rrd, record: bool) -> dict:
    policy = policy_on_plant(run_dir, params)
    spec, gamma, bound = policy.spec, policy.train["gamma"], policy.train["saturation_bound"]
    evaluator = policy.evaluator()
    roll = evaluator.rollout(policy.actor, policy.critic, features=True)
    result = {"run": str(run_dir), "env": spec.env, "algo": spec.algo, "obs_type": spec.obs_type,
              "size": spec.size, "objective": spec.objective, "steps": policy.train["steps"],
              "learner": policy.train.get("learner", "ddpg"),
              **({"layer1_mode": "auxiliary"} if policy.train.get("layer1_mode") == "auxiliary" else {}),
              "zero_action_return": zero_action_return(spec.env, policy.params),
              "seeds": episode_numbers(roll, policy.seeds, gamma, bound)}
    result["mean_return"] = float(np.mean([s["return"] for s in result["seeds"]]))
    episodes = [("", roll)]
    gen = _generalisation(policy, gamma, bound)
    if gen is not None:
        result["generalisation"] = gen[0]
        episodes.append(("generalisation/", gen[1]))
    name = f"{spec.env} o_{spec.obs_type} {spec.size // 1000}K {spec.algo}" + \
        (f" ({spec.objective})" if spec.objective else "")
    if record:
        rrd = Path(rrd) if rrd is not None else out / "eval.rrd"
        groups = [(p, r.first_episodes()) for p, r in episodes]
        recording.write(rrd, groups, evaluator.tasks[0], policy.seeds, bound,
                        recording_id=f"mlddpg-eval-{run_dir.name}")
        figures.recording_series(groups, evaluator.tasks[0], policy.seeds, bound,
                                 f"{rrd.name}: {name}", rrd.with_suffix(".png"))
        result["recording"], result["recording_png"] = str(rrd), str(rrd.with_suffix(".png"))
    figures.fig4(roll.first_episodes(), evaluator.tasks[0], policy.seeds, f"Fig. 4: {name}",
                 out / "fig4.png")
    figures.representation(roll.first_episodes(), evaluator.tasks[0], policy.seeds[0],
                           f"layer 1 of {name}: units against the state", out / "representation.png")
    write_text(out / layout.EVAL, json.dumps(result, indent=2) + "\n")
    return result
