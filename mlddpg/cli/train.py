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
    seeds_opt,
    threads_opt,
    user_errors,
)
from mlddpg.cli.help import default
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


PLANT_MISMATCH_OPT = typer.Option(False, "--plant-mismatch-ok", help="train although the params file's "
                                  "plant differs from the ERD's (the ERD's is used)")
MEMBERS_OPT = typer.Option(None, help="a YAML list of members trained as one batch, each a seed "
                           "and any of size, out, actor_lr, critic_lr, tau, critic_l2, "
                           "saturation_weight, td3_target_noise, td3_noise_clip, td3bc_alpha; one "
                           "run folder per out (default train_defaults.out of its size); --out: the "
                           "batch folder [default: .batch-FILE beside the first]")
CODE_CHANGE_OPT = typer.Option(False, "--allow-code-change", help="--resume a checkpoint written by "
                               "other learning code (the run then mixes two versions)")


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
    resume: bool = typer.Option(False, "--resume", help="continue from the run folder's checkpoint"),
    force: bool = typer.Option(False, "--force", help="start over in a run folder that holds a checkpoint"),
    plant_mismatch_ok: bool = PLANT_MISMATCH_OPT,
    online: bool = typer.Option(False, "--online", help="learn while collecting: one env step per seed per "
                                "learning step (from --data, or a --warmup of OU exploration)"),
    env: str | None = typer.Option(None, help=default("--online without --data: the plant or "
                                                      "Gymnasium id", "collect.env")),
    warmup: int | None = typer.Option(None, help=default("--online: OU steps per seed first",
                                                         "online.warmup")),
    replay: Path | None = typer.Option(None, help=REPLAY_HELP),
    allow_code_change: bool = CODE_CHANGE_OPT,
    members: Path | None = MEMBERS_OPT,
    threads: int | None = threads_opt("train", automatic=True),
    params: Path = ParamsOpt,
) -> None:
    """Train DDPG or ML-DDPG (one loop; --learner td3 | td3bc) on a fixed ERD, or --online while
    collecting."""
    from mlddpg.build.train_command import TrainRequest, train_built, train_out, train_settings
    from mlddpg.build.training import Resume, train_in
    from mlddpg.cli.progress import training_bar
    from mlddpg.pipeline.import_graph import code_identity

    p = load_params(params)
    r = TrainRequest(algo, learner, checked_obs(obs), data, size, model, seeds, steps, eval_interval,
                     tau, checkpoint_interval, snapshot_interval, checked_objective(objective),
                     layer1_mode, out, online, env, warmup, replay, threads, plant_mismatch_ok, members)
    d, c = train_settings(p, r)
    how = Resume(resume, code_identity("train"), allow_code_change,
                 notify=lambda line: err.print(line, highlight=False, soft_wrap=True))
    if members is not None:
        return _train_members(p, d, c, r, how, force)
    b = train_built(p, d, c, r)
    if not b.evaluation:
        err.print(f"{b.run.spec.data} names no env to evaluate on: training with evaluation off")
    out = train_out(d, r, b.fields)
    with training_bar(b.run) as advance:
        train_in(b, out, how, progress=advance, force=force)
    err.print(f"wrote {out}/curve.csv, policy.pt, checkpoint.pt, run.json"
              + (", data-s*.npz" if online else "")
              + (", policies/step-*.pt" if c.snapshot_interval else ""))


def _train_members(p, d, c, r, how, force: bool) -> None:
    """`mlddpg train --members FILE`: one batch, then one run folder per cell."""
    from mlddpg.build.members_run import train_batch
    from mlddpg.build.train_command import members_batch
    from mlddpg.cli.progress import training_bar

    batch = members_batch(p, d, c, r)
    if not batch.built.evaluation:
        err.print(f"{batch.built.run.spec.data} names no env to evaluate on: training with evaluation off")
    with training_bar(batch.built.run) as advance:
        train_batch(batch, how, progress=advance, force=force)
    err.print(f"trained {len(batch.built.run.members)} members in {batch.out}; wrote "
              + ", ".join(str(cell.out) for cell in batch.cells) + " (curve.csv, policy.pt, run.json)")
