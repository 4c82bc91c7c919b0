"""`mlddpg tune`: a seeded TPE search of params ``tune.space`` whose trials train as members of
batched runs, scored on the validation reference. It parses; ``mlddpg.build.tune_command``
resolves and runs the search."""

from __future__ import annotations

from pathlib import Path

import typer

from mlddpg.cli.app import ParamsOpt, app, checked_obs, err, load_params, obs_opt, user_errors
from mlddpg.cli.help import default
from mlddpg.config.algorithms import ALGORITHMS
from mlddpg.config.learners import LEARNERS


@app.command()
@user_errors
def tune(
    algo: str | None = typer.Option(None, help=default(" | ".join(ALGORITHMS), "train_defaults.algo")),
    learner: str | None = typer.Option(None, help=default(" | ".join(LEARNERS), "train.learner")),
    obs: str | None = obs_opt("train_defaults"),
    data: Path | None = typer.Option(None, help=default("ERD .npz", "train_defaults.data")),
    size: int | None = typer.Option(None, help=default("ERD prefix size", "train_defaults.size")),
    steps: int | None = typer.Option(None, help=default("learning steps per trial", "train.steps")),
    trials: int | None = typer.Option(None, help=default("trials in all", "tune.trials")),
    seeds_per_trial: int | None = typer.Option(None, help=default("seeds per trial", "tune.seeds_per_trial")),
    rounds: int | None = typer.Option(None, help=default("rounds (each asks trials / rounds)",
                                                         "tune.rounds")),
    select: str | None = typer.Option(None, help=default("rollout | fqe: what scores a trial (fqe: "
                                                         "fitted Q evaluation on the ERD alone; the "
                                                         "validation return beside it)", "tune.select")),
    resume: bool = typer.Option(False, "--resume", help="continue the search in --out (no finished "
                                "trial is repeated; a running group resumes from its checkpoint)"),
    out: Path | None = typer.Option(None, help=default("search folder", "tune.out")),
    params: Path = ParamsOpt,
) -> None:
    """Tune: a seeded TPE search (Optuna) of tune.space, its trials trained as members of
    batched runs and scored on the validation reference; trials.csv, best.yaml, report.md.
    Needs the tune extra."""
    from mlddpg.build.tune_command import TuneRequest, run_search, tune_search

    r = TuneRequest(algo, learner, checked_obs(obs), data, size, steps, trials, seeds_per_trial,
                    rounds, select, resume, out, params)
    s = tune_search(load_params(params), r)
    best = run_search(s, resume, progress=lambda line: err.print(line, highlight=False))
    err.print(f"best: trial {best['trial']} (score {best['score']:.2f}); wrote {s.out}/trials.csv, "
              f"best.yaml, report.md", highlight=False)
