"""The params.yaml keys an `mlddpg COMMAND ...` call reads: every field of the config sections
the command builds from (its config, its defaults, the learner's own sections, the model's
objective where a layer 1 comes from one) that its command line does not set.

``pipeline.deps`` lists them as each DVC stage's ``params:`` (so `dvc status` sees a change of
any value a stage computes with) and checks them; the decisions mirror ``build.offline_run``
and ``build.online_run`` (which default the objective, the learner, the layer-1 mode and the
paths) and err on the side of listing: a key listed but unused costs a rerun, a key unlisted
lets the cache lie. ``FLAGS`` maps each option of the commands to the key it sets;
tests/test_dvc_deps.py checks it against the options the CLI declares.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import fields

from mlddpg.config.algorithms import ALGORITHMS
from mlddpg.config.learners import LEARNERS
from mlddpg.config.params import (
    CollectConfig,
    EvalConfig,
    FQEConfig,
    NetworkConfig,
    OnlineConfig,
    PretrainConfig,
    PretrainDefaults,
    ReportConfig,
    TD3BCConfig,
    TD3Config,
    TrainConfig,
    TrainDefaults,
)
from mlddpg.config.tuning import TuneConfig

# params.yaml section -> the dataclasses whose fields it holds
SECTIONS: dict[str, tuple[type, ...]] = {
    "collect": (CollectConfig,), "network": (NetworkConfig,),
    "pretrain": (PretrainConfig, PretrainDefaults), "train": (TrainConfig, TrainDefaults),
    "td3": (TD3Config,), "td3bc": (TD3BCConfig,), "online": (OnlineConfig,), "eval": (EvalConfig,),
    "fqe": (FQEConfig,), "report": (ReportConfig,), "tune": (TuneConfig,),
}

# the pretrain settings an auxiliary objective reads (one-step objectives only: no horizon)
AUXILIARY_READS = ("lr", "reward_weight", "target_gradient", "ema")

# each command's options -> the params.yaml key the option sets (None: sets no key)
FLAGS: dict[str, dict[str, str]] = {
    "collect": {"--env": "collect.env", "--size": "collect.size", "--seed": "collect.seed",
                "--out": "collect.out"},
    "pretrain": {"--data": "pretrain.data", "--obs": "pretrain.obs", "--size": "pretrain.size",
                 "--seeds": "pretrain.seeds", "--steps": "pretrain.steps",
                 "--objective": "pretrain.objective", "--out": "pretrain.out",
                 "--threads": "pretrain.threads"},
    "train": {"--algo": "train.algo", "--learner": "train.learner", "--obs": "train.obs",
              "--data": "train.data", "--size": "train.size", "--model": "train.model",
              "--seeds": "train.seeds", "--steps": "train.steps", "--eval-interval": "train.eval_interval",
              "--tau": "train.tau", "--checkpoint-interval": "train.checkpoint_interval",
              "--snapshot-interval": "train.snapshot_interval", "--objective": "pretrain.objective",
              "--layer1-mode": "train.layer1_mode", "--out": "train.out", "--env": "collect.env",
              "--warmup": "online.warmup", "--threads": "train.threads"},
    "eval": {"--record": "eval.record", "--no-record": "eval.record", "--threads": "eval.threads"},
    "fqe": {"--steps": "fqe.steps", "--truth-episodes": "fqe.truth_episodes",
            "--threads": "fqe.threads"},
    "tune": {"--algo": "train.algo", "--learner": "train.learner", "--obs": "train.obs",
             "--data": "train.data", "--size": "train.size", "--steps": "train.steps",
             "--trials": "tune.trials", "--seeds-per-trial": "tune.seeds_per_trial",
             "--rounds": "tune.rounds", "--select": "tune.select", "--out": "tune.out"},
    "report": {"--runs": "report.runs", "--out": "report.out", "--evals": "report.evals",
               "--fqe": "report.fqe", "--probe": "report.probe", "--no-probe": "report.probe",
               "--final-steps": "report.final_steps"},
}


def section_keys(section: str) -> set[str]:
    """Every key of a params section (``train``: TrainConfig's and TrainDefaults' fields)."""
    return {f"{section}.{f.name}" for cls in SECTIONS[section] for f in fields(cls)}


def _options(call: list[str]) -> dict[str, str | None]:
    """``--flag value`` / ``--flag=value`` / bare ``--switch`` of a call -> value (None: bare)."""
    out, args = {}, call[2:]
    for i, a in enumerate(args):
        if not a.startswith("--"):
            continue
        name, eq, value = a.partition("=")
        nxt = args[i + 1] if i + 1 < len(args) else None
        out[name] = value if eq else (nxt if nxt is not None and not nxt.startswith("--") else None)
    return out


def _train_reads(opts: dict[str, str | None], own: set[str]) -> set[str]:
    """What `mlddpg train` reads of its own section ``own`` and beyond, as
    ``build.offline_run``/``online_run`` decide it: the learner's sections, the model's objective,
    the auxiliary objective's settings, the online loop's; no model path without a model."""
    keys = own | section_keys("network")
    learner = opts.get("--learner")
    for name in ([learner] if learner in LEARNERS else list(LEARNERS)):
        for s in LEARNERS[name].sections:
            keys |= section_keys(s)
    online, replay = "--online" in opts, "--replay" in opts
    auxiliary = opts.get("--layer1-mode") in (None, "auxiliary")   # None: train.layer1_mode's
    if "--objective" not in opts and "--model" not in opts and (
            _pretrained(opts) or auxiliary or online or replay):
        keys.add("pretrain.objective")
    if auxiliary:   # the objective's loss and its optimiser (``learn.auxiliary.attach``)
        keys |= {f"pretrain.{k}" for k in AUXILIARY_READS}
    if online or replay:   # the online model's pre-training and loss (``build.online_run``)
        keys |= {f"pretrain.{f.name}" for f in fields(PretrainConfig)} | section_keys("online")
    if online and "--data" not in opts:
        keys |= section_keys("collect")
    if "--model" in opts or not _pretrained(opts):   # train.model: the model path's template
        keys.discard("train.model")
    return keys


def reads(call: list[str]) -> set[str]:
    """The params.yaml keys ``call`` (``["mlddpg", COMMAND, ...]``) reads and does not set."""
    command = call[1] if len(call) > 1 else ""
    if command not in FLAGS:
        return set()
    opts = _options(call)
    # each command's own section is named as the command; READS widens (or narrows) it
    keys = READS.get(command, lambda _, own: own)(opts, section_keys(command))
    return keys - {FLAGS[command][o] for o in opts if o in FLAGS[command]}


def _pretrained(opts: dict[str, str | None]) -> bool:
    """Whether the call's layer 1 comes from a model file (``--algo``, else train.algo's: unknown)."""
    algo = opts.get("--algo")
    return algo is None or algo not in ALGORITHMS or ALGORITHMS[algo].layer1 == "pretrained"


# what a command reads, from its options and its own section's keys (the rest: that section)
READS: dict[str, Callable[[dict[str, str | None], set[str]], set[str]]] = {
    "pretrain": lambda _, own: own | section_keys("network"),
    "train": _train_reads,
    "report": lambda _, own: own | {"train.saturation_bound"},  # the curves' bound (a run's own wins)
}
