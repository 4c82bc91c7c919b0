"""The ``mlddpg`` command line: parse, load the config, call one library function.

typer and rich are used only here. Every option defaults from params.yaml (``--params`` picks
another file); bad input is one line on stderr and exit code 2.
"""

from __future__ import annotations

import contextlib
import functools
import os
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import typer
from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    ProgressColumn,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)
from rich.text import Text

from mlddpg.algos import ALGORITHMS, OBJECTIVE_NAMES, objective_suffix
from mlddpg.clihelp import collect_hint, default, pretrain_hint
from mlddpg.errors import DataError, SimulationError, TrainingDiverged, UserError
from mlddpg.plants import PLANTS, file_safe

app = typer.Typer(no_args_is_help=True, add_completion=False,
                  help="ML-DDPG (Munk, Kober, Babuska, CDC 2016) and DDPG on a fixed ERD.")
err = Console(stderr=True)



@app.callback()
def _root() -> None:
    """ML-DDPG (Munk, Kober, Babuska, CDC 2016) and DDPG on a fixed ERD."""


ParamsOpt = typer.Option(Path("params.yaml"), "--params",
                         help="params file: the source of every default shown here")


class RateColumn(ProgressColumn):
    """Items per second, with a unit."""

    def __init__(self, unit: str):
        super().__init__()
        self.unit = unit

    def render(self, task) -> Text:
        speed = task.finished_speed or task.speed
        return Text("" if speed is None else f"{speed:,.0f} {self.unit}/s", style="cyan")


@contextlib.contextmanager
def progress_bar(description: str, total: int, unit: str) -> Iterator[Callable[[int], None]]:
    columns = [TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
               RateColumn(unit), TimeElapsedColumn(), TimeRemainingColumn()]
    with Progress(*columns, console=err, transient=True) as bar:
        task = bar.add_task(description, total=total)
        yield lambda n: bar.advance(task, n)


def user_errors(fn):
    """Our errors as one line on stderr: a UserError exits 2, a failure of ours 1, Ctrl-C 130.
    ``MLDDPG_DEBUG=1`` re-raises instead, with the traceback."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except typer.Exit:
            raise
        except (UserError, SimulationError, TrainingDiverged, KeyboardInterrupt) as exc:
            if os.environ.get("MLDDPG_DEBUG") == "1":
                raise
            if isinstance(exc, KeyboardInterrupt):
                err.print("[bold red]interrupted[/]: no file was left half-written (a training run "
                          "keeps its last checkpoint: --resume continues it)", highlight=False)
                raise typer.Exit(130) from None
            head = "error" if isinstance(exc, UserError) else type(exc).__name__
            err.print(f"[bold red]{head}:[/] {exc}", highlight=False, soft_wrap=True)
            raise typer.Exit(2 if isinstance(exc, UserError) else 1) from None
        except Exception as exc:  # a bug of ours: one line, the traceback on request
            if os.environ.get("MLDDPG_DEBUG") == "1":
                raise
            first = str(exc).splitlines()[0] if str(exc) else ""
            err.print(f"[bold red]internal error:[/] {type(exc).__name__}: {first} "
                      "(MLDDPG_DEBUG=1 shows the traceback)", highlight=False, soft_wrap=True)
            raise typer.Exit(1) from None

    return wrapper


def _params(path: Path):
    from mlddpg.config import load_params

    explicit = path != Path("params.yaml")
    return load_params(path if (explicit or path.exists()) else None)


def _collect_plant(p, c, out: Path) -> None:
    from mlddpg import collect as collector
    from mlddpg import erd
    from mlddpg.envs import make_builders

    make_builders(c.env, p)  # an env that cannot be built fails here, before the progress bar
    with progress_bar(f"collect {c.env} seed {c.seed}", c.size, "transitions") as advance:
        data = collector.collect(p, c.env, c.size, c.seed, progress=advance)
    erd.save(data, out)
    err.print(f"wrote {out}: {data.size} transitions, {data.meta['episodes']} episodes")


def _collect_minari(p, dataset: str, seed: int, eval_env: str | None, out: Path) -> None:
    from mlddpg import erd
    from mlddpg.minari_io import import_dataset

    data = import_dataset(dataset, p, seed, eval_env)
    erd.save(data, out)
    note = "" if data.meta["evaluation"] else "; it names no env: training runs with evaluation off"
    err.print(f"wrote {out}: {data.size} transitions, {data.meta['episodes']} episodes of Minari "
              f"dataset {dataset} (plant {data.meta['env']}){note}")


@app.command()
@user_errors
def collect(
    env: str | None = typer.Option(None, help=default(f"benchmark: {' | '.join(PLANTS)} or any Gymnasium id "
                                                      "with Box actions (e.g. Pendulum-v1)", "collect.env")),
    size: int | None = typer.Option(None, help=default("number of transitions", "collect.size")),
    seed: int | None = typer.Option(None, help=default("seed of every random stream", "collect.seed")),
    out: Path | None = typer.Option(None, help=default("output .npz", "collect.out")),
    minari: str | None = typer.Option(None, help="import this whole local Minari dataset "
                                      "instead of collecting (found through MINARI_DATASETS_PATH; "
                                      "also --env minari:ID; --size does not apply)"),
    eval_env: str | None = typer.Option(None, help="with --minari: evaluate on this env id "
                                        "(default: the dataset's own env)"),
    params: Path = ParamsOpt,
) -> None:
    """Collect an Experience Replay Database with the Ornstein-Uhlenbeck random policy (or
    import a Minari dataset as one)."""
    from mlddpg.atomic import ensure_parent
    from mlddpg.plants import plant

    p = _params(params)
    if env is not None:
        plant(env)
    if size is not None and size <= 0:
        raise UserError(f"--size must be > 0, got {size}")
    c = _override(p.collect, env=env, size=size, seed=seed, out=None if out is None else str(out))
    if minari is None and c.env.startswith("minari:"):  # the pipeline's spelling of --minari
        minari = c.env.removeprefix("minari:")
    if minari is not None:
        name = "minari-" + file_safe(minari)
        out = ensure_parent(_template(c.out, env=name, seed=c.seed))
        return _collect_minari(p, minari, c.seed, eval_env, out)
    out = ensure_parent(_template(c.out, env=file_safe(c.env), seed=c.seed))
    _collect_plant(p, c, out)


@app.command()
@user_errors
def export(
    minari: str = typer.Option(..., help="the Minari dataset id to write, e.g. me/pendulum-ou-v0"),
    data: Path = typer.Option(..., help="ERD .npz"),
    obs: str = typer.Option("state", help="observation type the dataset holds: state | unrelated "
                            "| redundant"),
    params: Path = ParamsOpt,
) -> None:
    """Write an ERD as a Minari dataset (under MINARI_DATASETS_PATH)."""
    from mlddpg.envs import make_task, with_plant
    from mlddpg.minari_io import export_dataset

    p = _params(params)
    erd_ = _load_prefix(data, None, p)
    env = erd_.meta["env"]
    task = make_task(env, with_plant(p, env, erd_.meta["env_params"]), "train") \
        if erd_.meta.get("evaluation", True) else None
    low = task.action_low if task is not None else erd_.arrays["action"].min(0)
    high = task.action_high if task is not None else erd_.arrays["action"].max(0)
    where = export_dataset(erd_, minari, _obs(obs), np.broadcast_to(low, (erd_.meta["action_dim"],)),
                           np.broadcast_to(high, (erd_.meta["action_dim"],)))
    err.print(f"wrote Minari dataset {minari} ({erd_.size} transitions, o_{obs}) at {where}")


def _torch_setup(threads: int) -> None:
    from mlddpg.runtime import setup_threads

    setup_threads(threads)


def _template(text: str, **fields) -> Path:
    return Path(str(text).format(**fields))


def _override(cfg, **cli):
    """The stage config with every option given on the command line replacing its default;
    the stage's own validation runs again on the result."""
    import dataclasses

    return dataclasses.replace(cfg, **{k: v for k, v in cli.items() if v is not None})


def _load_prefix(data: Path, size: int | None, p=None):
    """The ERD's first ``size`` transitions (all with None); a missing file says how to make it."""
    from mlddpg import erd

    if not data.is_file() and p is not None:
        raise DataError(f"{data}: ERD file not found; {collect_hint(data, p.collect.env)}")
    whole = erd.load(data)
    return whole if size is None else whole.prefix(size)


def _obs_opt(section: str):
    return typer.Option(None, help=default("observation type: unrelated | redundant | state "
                                           "(a control)", f"{section}.obs"))


def _seeds_opt(section: str):
    return typer.Option(None, help=default("seeds, e.g. 0-4 or 0,3,7 (a batch dimension)",
                                           f"{section}.seeds"))


def _objective(name: str) -> str:
    if name not in OBJECTIVE_NAMES:
        raise UserError(f"unknown --objective {name!r}; choose one of {', '.join(OBJECTIVE_NAMES)}")
    return name


def _obs(obs: str) -> str:
    from mlddpg.config import INPUT_TYPES

    if obs not in INPUT_TYPES:
        raise UserError(f"unknown --obs {obs!r}; choose one of {', '.join(INPUT_TYPES)}")
    return obs


@app.command()
@user_errors
def pretrain(
    data: Path | None = typer.Option(None, help=default("ERD .npz", "pretrain_defaults.data")),
    obs: str | None = _obs_opt("pretrain_defaults"),
    size: int | None = typer.Option(None, help=default("ERD prefix size", "pretrain_defaults.size")),
    seeds: str | None = _seeds_opt("pretrain_defaults"),
    steps: int | None = typer.Option(None, help=default("pre-training steps M", "pretrain.steps")),
    objective: str | None = typer.Option(None, help=default(" | ".join(OBJECTIVE_NAMES)
                                                            + " (layer 1's pre-training loss)",
                                                            "pretrain.objective")),
    out: Path | None = typer.Option(None, help=default("output model .pt (loss curve beside it)",
                                                       "pretrain_defaults.out")),
    params: Path = ParamsOpt,
) -> None:
    """Pre-train the model network with L_m (ML-DDPG step 1)."""
    from mlddpg import pretrain as pre
    from mlddpg.atomic import ensure_parent
    from mlddpg.seeding import parse_seeds

    p = _params(params)
    d = _override(p.pretrain_defaults, obs=obs and _obs(obs), size=size, seeds=seeds)
    c = _override(p.pretrain, steps=steps, objective=objective and _objective(objective))
    seed_list = parse_seeds(d.seeds)
    data = Path(data or d.data)
    whole = _load_prefix(data, None, p)
    erd_ = whole.prefix(d.size)
    out = ensure_parent(out or _template(d.out, env=file_safe(erd_.meta["env"]), obs=d.obs,
                                         size=d.size, objective=objective_suffix(c.objective)))
    _torch_setup(c.threads)
    with progress_bar(f"pretrain {c.objective} {d.obs} {d.size} seeds {d.seeds}", c.steps,
                      "steps") as advance:
        result = pre.fit(erd_, d.obs, seed_list, c, p.network, progress=advance)
    result.held_out = pre.held_out_loss(result.model, whole, d.obs, d.size, c)
    pre.save(result, out, obs_type=d.obs, data=erd_, net=p.network, cfg=c, data_path=str(data))
    last = result.curve[result.curve[:, 0] == result.curve[:, 0].max(), 2]
    err.print(f"wrote {out} (final {c.objective} loss, mean over seeds, {last.mean():.4g}) and "
              f"{pre.loss_curve_path(out)}")


def _plant_of(p, erd_, data: Path, allow: bool):
    """The run's plant is the one its ERD recorded; ``params`` must agree unless ``allow``."""
    from mlddpg.envs import plant_differences, with_plant

    env = erd_.meta["env"]
    diff = plant_differences(p, env, erd_.meta["env_params"])
    if diff and not allow:
        raise UserError(f"{data} was collected on another plant than the params file's: "
                        + "; ".join(diff) + " (--plant-mismatch-ok trains on the data's plant)")
    return with_plant(p, env, erd_.meta["env_params"])


def _build_run(p, d, c, data: Path, model: Path | None, allow_plant: bool, objective: str):
    """Everything `mlddpg train` hands to the trainer: the run, its transitions, its layer 1."""
    from mlddpg import layer1
    from mlddpg.algos import algorithm
    from mlddpg.envs import plant, plant_config
    from mlddpg.replay import Transitions
    from mlddpg.run import RunSpec
    from mlddpg.schema import to_dict
    from mlddpg.seeding import parse_seeds
    from mlddpg.trainer import Run

    seed_list, algo = parse_seeds(d.seeds), algorithm(d.algo)
    erd_ = _load_prefix(data, d.size, p)
    env = erd_.meta["env"]
    run_params = _plant_of(p, erd_, data, allow_plant)
    pretrained = algo.layer1 == "pretrained"
    fields = dict(env=file_safe(env), obs=d.obs, size=d.size, algo=d.algo,
                  objective=objective_suffix(objective if pretrained else None))
    model_path = Path(model or _template(d.model, **fields)) if pretrained else None
    if model_path is not None and not model_path.is_file():
        raise DataError(f"{model_path}: model file not found; "
                        + pretrain_hint(model_path, data, d.obs, d.size, d.seeds))
    req = layer1.Layer1Request(erd_, d.obs, seed_list, p.network, model_path, objective)
    state_layer = layer1.state_layer(algo.layer1, req)
    spec = RunSpec(env, d.algo, d.obs, seed_list, str(data), d.size,
                   None if model_path is None else str(model_path),
                   objective if pretrained else None)
    plant_record = to_dict(plant_config(run_params, plant(env).name))
    run = Run(spec, c, p.network, plant_record)
    fields["evaluation"] = erd_.meta.get("evaluation", True)
    return run, run_params, Transitions.from_erd(erd_, d.obs), state_layer, fields


def _prepare_run_folder(out: Path, resume: bool, force: bool) -> None:
    """A folder holding a checkpoint is continued (--resume) or started over (--force, which
    removes every file of the earlier run first), never overwritten by accident."""
    from mlddpg.atomic import ensure_parent

    if (out / "checkpoint.pt").exists() and not (resume or force):
        raise UserError(f"{out} holds a checkpoint of an earlier run: --resume continues it, "
                        "--force starts over")
    if force and not resume:
        for name in ("policy.pt", "run.json", "curve.csv", "checkpoint.pt"):
            (out / name).unlink(missing_ok=True)
        for stale in out.glob("data-s*.npz"):  # an online run's data
            stale.unlink()
    ensure_parent(out / "curve.csv")


def _curve_evaluator(run, run_params, tr, evaluation: bool):
    from mlddpg.curve_eval import CurveEvaluator, NoEvaluation

    if not evaluation:
        err.print(f"{run.spec.data} names no env to evaluate on: training with evaluation off")
        return NoEvaluation()
    c = run.train
    return CurveEvaluator(run.spec.env, run_params, run.spec.obs_type, run.spec.seeds,
                          tr.action_mean, tr.action_std, c.gamma, c.saturation_bound,
                          workers=c.eval_workers, threads=1)


def _run_training(run, source, evaluator, out: Path, state_layer, resume: bool) -> None:
    from mlddpg import trainer

    columns = [TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
               RateColumn("steps"), TextColumn("eval return {task.fields[ret]}"),
               TimeElapsedColumn(), TimeRemainingColumn()]
    with Progress(*columns, console=err, transient=True) as bar:
        trainer.train(run, source, evaluator, out, state_layer, resume=resume,
                      progress=_train_progress(run, bar))


def _train_progress(run, bar):
    task = bar.add_task(f"{run.spec.algo} {run.spec.obs_type} {run.spec.size} seeds "
                        f"{','.join(map(str, run.spec.seeds))}", total=run.train.steps, ret="-")

    def advance(n: int, ret: float | None) -> None:
        bar.advance(task, n)
        if ret is not None:
            bar.update(task, ret=f"{ret:.1f}")

    return advance


def _online_build(p, d, c, env: str | None, data: Path | None, warmup: int | None, objective: str):
    """`mlddpg train --online`: the given ERD prefix (its plant) or a warm-up on ``env``."""
    from mlddpg import online_build

    if data is None:
        return online_build.online_run(p, d, c, env or p.collect.env, None, p, None, warmup,
                                       objective)
    erd_ = _load_prefix(data, d.size, p)
    return online_build.online_run(p, d, c, erd_.meta["env"], erd_, _plant_of(p, erd_, data, False),
                                   str(data), warmup, objective)


def _replay_build(p, d, c, run_dir: Path, seeds: str | None, obs: str | None, steps: int | None,
                  objective: str):
    """`mlddpg train --replay RUN`: RUN's seeds and obs unless given, its data's plant."""
    from mlddpg import online_build
    from mlddpg.run import read_run_json
    from mlddpg.seeding import parse_seeds

    info = read_run_json(run_dir / "run.json")
    if "online" not in info or "replay_of" in info["online"]:
        raise UserError(f"{run_dir} is no `mlddpg train --online` run (--replay learns offline "
                        "on the data an online run collected)")
    seed_list = parse_seeds(seeds) if seeds else list(info["seeds"])
    erds = online_build.replay_erds(run_dir, info, seed_list)
    run_params = _plant_of(p, erds[0], run_dir / f"data-s{seed_list[0]}.npz", False)
    return online_build.replay_run(p, d, online_build.replay_steps(c, info, steps), run_dir, erds,
                                   run_params, seed_list, obs or info["obs_type"], objective)


REPLAY_HELP = ("learn offline on the data an --online run collected: seed k on RUN/data-s<k>.npz, "
               "scaled as that run [default: --seeds and --obs of that run]")


@app.command()
@user_errors
def train(
    algo: str | None = typer.Option(None, help=default(" | ".join(ALGORITHMS), "train_defaults.algo")),
    obs: str | None = _obs_opt("train_defaults"),
    data: Path | None = typer.Option(None, help=default("ERD .npz", "train_defaults.data")),
    size: int | None = typer.Option(None, help=default("ERD prefix size", "train_defaults.size")),
    model: Path | None = typer.Option(None, help=default("pre-trained model .pt (mlddpg)",
                                                         "train_defaults.model")),
    seeds: str | None = _seeds_opt("train_defaults"),
    steps: int | None = typer.Option(None, help=default("learning steps", "train.steps")),
    eval_interval: int | None = typer.Option(None, help=default("learning steps between evaluations",
                                                                "train.eval_interval")),
    tau: float | None = typer.Option(None, help=default("soft target update rate", "train.tau")),
    checkpoint_interval: int | None = typer.Option(None, help=default("steps between checkpoints",
                                                                      "train.checkpoint_interval")),
    objective: str | None = typer.Option(None, help=default("the model's pre-training objective "
                                                            "(path templates; checked against "
                                                            "the model)", "pretrain.objective")),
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
    params: Path = ParamsOpt,
) -> None:
    """Train DDPG or ML-DDPG (one loop) on a fixed ERD, or --online while collecting."""
    p = _params(params)
    if algo is not None and algo not in ALGORITHMS:
        raise UserError(f"unknown --algo {algo!r}; choose one of {', '.join(ALGORITHMS)}")
    if min(v for v in (steps, eval_interval, checkpoint_interval, 1) if v is not None) <= 0:
        raise UserError("--steps, --eval-interval and --checkpoint-interval must be > 0")
    d = _override(p.train_defaults, algo=algo, obs=obs and _obs(obs), size=size, seeds=seeds)
    c = _override(p.train, steps=steps, eval_interval=eval_interval,
                  checkpoint_interval=checkpoint_interval, tau=tau)
    objective = _objective(objective) if objective else p.pretrain.objective
    if replay is not None or online:
        if replay is not None and (online or any(v is not None for v in (data, model, size, env,
                                                                         warmup))):
            raise UserError("--replay learns from an online run's data: no --online, --data, "
                            "--model, --size, --env, --warmup")
        b = _replay_build(p, d, c, replay, seeds, obs and _obs(obs), steps, objective) if replay \
            else _online_build(p, d, c, env, data, warmup, objective)
        run, run_params, tr, state_layer, fields = b.run, b.params, b.source, b.state_layer, b.fields
        evaluation = True  # a plant to step is a plant to evaluate on
    else:
        run, run_params, tr, state_layer, fields = _build_run(p, d, c, Path(data or d.data), model,
                                                              plant_mismatch_ok, objective)
        evaluation = fields.pop("evaluation")
    out = Path(out or _template(d.out, **fields))
    _prepare_run_folder(out, resume, force)
    _run_training(run, tr, _curve_evaluator(run, run_params, tr, evaluation), out, state_layer,
                  resume)
    err.print(f"wrote {out}/curve.csv, policy.pt, checkpoint.pt, run.json"
              + (", data-s*.npz" if online else ""))


@app.command("eval")
@user_errors
def eval_(
    run_dir: Path = typer.Argument(..., help="run folder (holds policy.pt)"),
    rrd: Path | None = typer.Option(None, help="Rerun recording (default OUT/eval.rrd)"),
    out: Path | None = typer.Option(None, help="folder for eval.json and fig4.png (default RUN_DIR)"),
    record: bool | None = typer.Option(None, "--record/--no-record",
                                       help=default("write the .rrd", "eval.record")),
    params: Path = ParamsOpt,
) -> None:
    """Roll out each seed's final policy on the evaluation reference; Rerun .rrd, Fig. 4, JSON."""
    from mlddpg.evaluate import evaluate_run

    p = _params(params)
    c = _override(p.eval, record=record)
    _torch_setup(c.threads)
    result = evaluate_run(run_dir, p, out=out, rrd=rrd, record=c.record)
    where = Path(out or run_dir)
    err.print(f"mean return {result['mean_return']:.1f} over seeds {[s['seed'] for s in result['seeds']]} "
              f"(zero action {result['zero_action_return']:.1f}); wrote {where}/eval.json, fig4.png, "
              "representation.png"
              + (f", {result['recording']}" if "recording" in result else ""))


@app.command()
@user_errors
def report(
    runs: str | None = typer.Option(None, help=default("folder of run folders (several: "
                                                       "comma-separated)", "report.runs")),
    out: Path | None = typer.Option(None, help=default("report folder", "report.out")),
    evals: Path | None = typer.Option(None, help=default("folder of `mlddpg eval` outputs; only "
                                                         "those of the reported runs are used",
                                                         "report.evals")),
    probe: bool | None = typer.Option(None, "--probe/--no-probe",
                                      help=default("representation probe", "report.probe")),
    params: Path = ParamsOpt,
) -> None:
    """Table II beside the paper, paired comparison, Fig. 3, the probe: report.md + PNG + JSON."""
    from mlddpg.report import build_report

    p = _params(params)
    c = _override(p.report, runs=runs, out=None if out is None else str(out),
                  evals=None if evals is None else str(evals), probe=probe)
    _torch_setup(1)
    build_report(c.runs, c.out, p, c, probe=c.probe)
    err.print(f"wrote {c.out}/report.md, metrics.json and figures")


@app.command()
@user_errors
def sweep(
    address: str | None = typer.Option(None, help="a running Ray cluster to join (e.g. "
                                       "ray://head:10001 or head:6379) [default: a local Ray "
                                       "on this machine's cores]"),
    only: str | None = typer.Option(None, help="a glob over dvc.yaml's stage names: those "
                                    "stages and what they depend on [default: every stage]"),
    retries: int = typer.Option(2, help="retries of a stage whose worker process died"),
) -> None:
    """The stages of dvc.yaml on params.yaml, as `dvc repro` runs them, as Ray tasks side by
    side; outputs at the same paths and recorded in dvc.lock. Needs the ray extra."""
    try:
        from mlddpg.sweep_ray import run_sweep
    except ImportError as exc:
        raise UserError(f"mlddpg sweep needs Ray and DVC: pip install -e '.[ray]' ({exc})") from None
    if retries < 0:
        raise UserError("--retries must be >= 0")
    if not Path("dvc.yaml").is_file():
        raise UserError("no dvc.yaml here: run mlddpg sweep in the project's root")
    try:
        result = run_sweep(Path("."), err, address, only, retries)
    except KeyboardInterrupt:
        err.print("[bold red]interrupted[/]: every finished stage is written and in dvc.lock; "
                  "a new sweep runs the rest", highlight=False)
        raise typer.Exit(130) from None
    for name, calls in result.resumed.items():
        err.print(f"stage {name}: resumed from its checkpoint after a lost worker "
                  f"({'; '.join(calls)})", highlight=False, soft_wrap=True)
    for name, why in result.errors.items():
        err.print(f"[bold red]stage failed:[/] {name}: {why}", highlight=False, soft_wrap=True)
    blocked = result.count("blocked")
    err.print(f"sweep: {result.count('done')} ran, {result.count('skipped')} skipped, "
              f"{result.count('failed')} failed" + (f", {blocked} not run (upstream failed)"
                                                     if blocked else ""))
    if result.errors:
        raise typer.Exit(1)


if __name__ == "__main__":
    app()
