"""`mlddpg train`: DDPG or ML-DDPG (one loop) on a fixed ERD, --online while collecting, or
--replay on an online run's data. It parses; ``mlddpg.build`` loads and builds the run."""

from __future__ import annotations

from pathlib import Path

import typer

from mlddpg.cli.app import (
    ParamsOpt,
    app,
    checked_objective,
    checked_obs,
    err,
    load_params,
    obs_opt,
    override,
    seeds_opt,
    template,
    threads_for,
    threads_opt,
    user_errors,
)
from mlddpg.cli.help import default
from mlddpg.common.errors import UserError
from mlddpg.config.algorithms import ALGORITHMS
from mlddpg.config.learners import LEARNERS
from mlddpg.config.params import LAYER1_MODES

REPLAY_HELP = ("learn offline on the data an --online run collected: seed k on RUN/data-s<k>.npz, "
               "scaled as that run [default: --seeds and --obs of that run]")


OBJECTIVE_OPT = typer.Option(None, help=default("the model's pre-training objective (path templates; "
                                                "checked against the model) [default with --model: "
                                                "the model's]", "pretrain.objective"))
LAYER1_OPT = typer.Option(None, "--layer1-mode", help=default(
    " | ".join(LAYER1_MODES) + " (auxiliary: layer 1 keeps learning with the objective's loss "
    "beside the critic's)", "train.layer1_mode"))
SNAPSHOT_OPT = typer.Option(None, help=default("keep the policy every n learning steps in "
                                               "OUT/policies/step-<n>.pt (0: off; for `mlddpg fqe`)",
                                               "train.snapshot_interval"))


def _built(p, d, c, data, model, size, env, warmup, replay, online, seeds, obs, steps, objective,
           plant_mismatch_ok):
    from mlddpg.build import offline_run, online_run
    from mlddpg.build.inputs import load_prefix

    if replay is not None:
        if online or any(v is not None for v in (data, model, size, env, warmup)):
            raise UserError("--replay learns from an online run's data: no --online, --data, "
                            "--model, --size, --env, --warmup")
        return online_run.replay_from(p, d, c, replay, seeds, obs, steps,
                                      objective or p.pretrain.objective)
    if online:
        return online_run.online_from(p, d, c, env, data, warmup, objective or p.pretrain.objective)
    data = Path(data or d.data)
    return offline_run.offline_run(p, d, c, load_prefix(data, d.size, p), data, model,
                                   plant_mismatch_ok, objective)


def _settings(p, algo, obs, size, seeds, steps, eval_interval, checkpoint_interval, tau, threads,
              learner=None, snapshot_interval=None, layer1_mode=None):
    """The run's defaults and train settings: params with the flags given on top."""
    for flag, value, names in (("algo", algo, ALGORITHMS), ("learner", learner, LEARNERS),
                               ("layer1-mode", layer1_mode, LAYER1_MODES)):
        if value is not None and value not in names:
            raise UserError(f"unknown --{flag} {value!r}; choose one of {', '.join(names)}")
    if min(v for v in (steps, eval_interval, checkpoint_interval, 1) if v is not None) <= 0:
        raise UserError("--steps, --eval-interval and --checkpoint-interval must be > 0")
    if snapshot_interval is not None and snapshot_interval < 0:
        raise UserError(f"--snapshot-interval must be >= 0 (0: off), got {snapshot_interval}")
    d = override(p.train_defaults, algo=algo, obs=obs, size=size, seeds=seeds)
    c = override(p.train, steps=steps, eval_interval=eval_interval,
                 checkpoint_interval=checkpoint_interval, tau=tau, learner=learner,
                 snapshot_interval=snapshot_interval, layer1_mode=layer1_mode,
                 threads=threads_for(threads, automatic=True))
    return d, c


@app.command()
@user_errors
def train(
    algo: str | None = typer.Option(None, help=default(" | ".join(ALGORITHMS), "train_defaults.algo")),
    learner: str | None = typer.Option(None, help=default(" | ".join(LEARNERS) + " (how actor and "
                                                          "critic learn)", "train.learner")),
    obs: str | None = obs_opt("train_defaults"),
    data: Path | None = typer.Option(None, help=default("ERD .npz", "train_defaults.data")),
    size: int | None = typer.Option(None, help=default("ERD prefix size", "train_defaults.size")),
    model: Path | None = typer.Option(None, help=default("pre-trained model .pt (mlddpg)",
                                                         "train_defaults.model")),
    seeds: str | None = seeds_opt("train_defaults"),
    steps: int | None = typer.Option(None, help=default("learning steps", "train.steps")),
    eval_interval: int | None = typer.Option(None, help=default("learning steps between evaluations",
                                                                "train.eval_interval")),
    tau: float | None = typer.Option(None, help=default("soft target update rate", "train.tau")),
    checkpoint_interval: int | None = typer.Option(None, help=default("steps between checkpoints",
                                                                      "train.checkpoint_interval")),
    snapshot_interval: int | None = SNAPSHOT_OPT,
    objective: str | None = OBJECTIVE_OPT,
    layer1_mode: str | None = LAYER1_OPT,
    out: Path | None = typer.Option(None, help=default("run folder", "train_defaults.out")),
    resume: bool = typer.Option(False, help="continue from the run folder's checkpoint"),
    force: bool = typer.Option(False, help="start over in a run folder that holds a checkpoint"),
    plant_mismatch_ok: bool = typer.Option(False, help="train although the params file's plant "
                                           "differs from the ERD's (the ERD's is used)"),
    online: bool = typer.Option(False, help="learn while collecting: one env step per seed per "
                                "learning step (from --data, or a --warmup of OU exploration)"),
    env: str | None = typer.Option(None, help=default("--online without --data: the plant or "
                                                      "Gymnasium id", "collect.env")),
    warmup: int | None = typer.Option(None, help=default("--online: OU steps per seed first",
                                                         "online.warmup")),
    replay: Path | None = typer.Option(None, help=REPLAY_HELP),
    allow_code_change: bool = typer.Option(False, help="--resume a checkpoint written by other "
                                           "learning code (the run then mixes two versions)"),
    threads: int | None = threads_opt("train", automatic=True),
    params: Path = ParamsOpt,
) -> None:
    """Train DDPG or ML-DDPG (one loop; --learner td3 | td3bc) on a fixed ERD, or --online while
    collecting."""
    from mlddpg.build.training import train_in
    from mlddpg.cli.progress import training_bar
    from mlddpg.learn.trainer import Resume
    from mlddpg.pipeline.import_graph import code_identity

    p = load_params(params)
    obs = checked_obs(obs)
    d, c = _settings(p, algo, obs, size, seeds, steps, eval_interval, checkpoint_interval, tau, threads,
                     learner, snapshot_interval, layer1_mode)
    objective = checked_objective(objective)  # None: --model's, else pretrain.objective
    b = _built(p, d, c, data, model, size, env, warmup, replay, online, seeds, obs,
               steps, objective, plant_mismatch_ok)
    if not b.evaluation:
        err.print(f"{b.run.spec.data} names no env to evaluate on: training with evaluation off")
    out = Path(out or template(d.out, **b.fields))
    how = Resume(resume, code_identity("train"), allow_code_change,
                 notify=lambda line: err.print(line, highlight=False, soft_wrap=True))
    with training_bar(b.run) as advance:
        train_in(b, out, how, progress=advance, force=force)
    err.print(f"wrote {out}/curve.csv, policy.pt, checkpoint.pt, run.json"
              + (", data-s*.npz" if online else "")
              + (", policies/step-*.pt" if c.snapshot_interval else ""))
