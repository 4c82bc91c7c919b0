"""`mlddpg tune` composed: a seeded TPE search (Optuna, ask-and-tell, its journal in the output
folder) whose trials train as members of batched runs (``build.members_run``), scored on the
validation reference in their final window alone; the search's trials.csv, best.yaml and
report.md.

Round r asks its share of ``tune.trials``. Its trials are grouped by the searched keys that
change the learning step's graph (``config.tuning.graph_keys``): one batched run per group,
members = trials x seeds, each trial a run folder (trials/t<n>). The round's scores are told
to Optuna in trial order once all its groups have finished. Trial n is asked with a sampler
seeded ``tune.sampler_seed + n`` that sees only the finished trials, so what it asks depends
on nothing an interruption changes: a resumed search asks, trains and tells what an
uninterrupted one does, and ends with the same best trial.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from mlddpg.build.members_run import members_built, train_batch
from mlddpg.build.offline_run import Built
from mlddpg.build.requests import configured
from mlddpg.common.atomic import ensure_parent, write_text
from mlddpg.common.errors import UserError
from mlddpg.common.threads import EVALUATION_THREADS
from mlddpg.config.algorithms import algorithm
from mlddpg.config.learners import learner_suffix
from mlddpg.config.params import Params, TrainConfig, TrainDefaults
from mlddpg.config.plants import file_safe
from mlddpg.config.tuning import MEMBER_KEYS, Dimension, TuneConfig, check_space, graph_keys, with_values
from mlddpg.learn.trainer import Resume
from mlddpg.runs import layout

JOURNAL, TRIALS, BEST, REPORT = "journal.log", "trials.csv", "best.yaml", "report.md"


@dataclass(frozen=True)
class TuneRequest:
    """`mlddpg tune`'s command line; None where an option was not given."""

    algo: str | None = None
    learner: str | None = None
    obs: str | None = None
    data: Path | None = None
    size: int | None = None
    steps: int | None = None
    trials: int | None = None
    seeds_per_trial: int | None = None
    rounds: int | None = None
    select: str | None = None
    resume: bool = False
    out: Path | None = None
    params_file: Path | None = None   # the params file in effect (best.yaml starts from it)


@dataclass(frozen=True)
class Search:
    """A search resolved: its settings, space, data and folder."""

    params: Params
    defaults: TrainDefaults
    train: TrainConfig
    tune: TuneConfig
    dims: tuple[Dimension, ...]
    data: Path
    out: Path
    source: Path | None


def optuna_module():
    """Optuna, or one line naming the extra that installs it."""
    try:
        import optuna
    except ImportError:
        raise UserError("mlddpg tune needs Optuna: pip install 'mlddpg[tune]'") from None
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    return optuna


def tune_search(p: Params, r: TuneRequest) -> Search:
    """Every default of `mlddpg tune` resolved and the space checked against the params."""
    d = configured(p.train_defaults, "train", algo=r.algo, obs=r.obs, size=r.size)
    c = configured(p.train, "train", steps=r.steps, learner=r.learner)
    t = configured(p.tune, "tune", trials=r.trials, seeds_per_trial=r.seeds_per_trial, rounds=r.rounds,
                   select=r.select)
    dims = t.dimensions()
    if not dims:
        raise UserError("tune.space is empty: give it at least one params key to search")
    check_space(p, dims)
    if c.steps < p.report.final_steps:
        raise UserError(f"--steps {c.steps} is shorter than the final window a trial is scored on "
                        f"(report.final_steps {p.report.final_steps})")
    data = Path(r.data or d.data)
    from mlddpg.build.inputs import load_prefix

    env = load_prefix(data, None, p).meta["env"]
    out = Path(r.out or str(t.out).format(env=file_safe(env), obs=d.obs, size=d.size, algo=d.algo,
                                          learner=learner_suffix(c.learner)))
    return Search(p, d, c, t, dims, data, out, r.params_file)


def _distribution(optuna, d: Dimension):
    if d.choices is not None:
        return optuna.distributions.CategoricalDistribution(list(d.choices))
    if d.integer:
        return optuna.distributions.IntDistribution(d.low, d.high, log=d.log)
    return optuna.distributions.FloatDistribution(float(d.low), float(d.high), log=d.log)


def _study(optuna, s: Search, resume: bool):
    journal = s.out / JOURNAL
    if journal.exists() and not resume:
        raise UserError(f"{s.out} holds a search ({JOURNAL}): --resume continues it")
    ensure_parent(journal)
    storage = optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(str(journal)))
    return optuna.create_study(study_name="tune", storage=storage, direction="maximize",
                               load_if_exists=True)


def _round_trials(optuna, study, s: Search, r: int, n: int) -> list:
    """Round r's trials (number, values): those a resumed search already asked, then new ones,
    trial k asked by a sampler seeded ``sampler_seed + k`` that sees the finished trials only."""
    dist = {d.key: _distribution(optuna, d) for d in s.dims}
    have = [t for t in study.get_trials(deepcopy=False) if t.user_attrs.get("round") == r]
    while len(have) < n:
        number = len(study.get_trials(deepcopy=False))
        study.sampler = optuna.samplers.TPESampler(seed=s.tune.sampler_seed + number)
        study.ask(dist).set_user_attr("round", r)
        have = [t for t in study.get_trials(deepcopy=False) if t.user_attrs.get("round") == r]
    return sorted(((t.number, dict(t.params), t.value) for t in have), key=lambda x: x[0])


def trial_seeds(t: TuneConfig, number: int) -> list[int]:
    """Trial ``number``'s seeds: ``first_seed + number * seeds_per_trial`` on."""
    first = t.first_seed + number * t.seeds_per_trial
    return list(range(first, first + t.seeds_per_trial))


def _groups(trials: list, keys: tuple[str, ...]) -> list[tuple[dict, list]]:
    """Trials grouped by their values of the graph's keys, in order of first appearance."""
    out: dict[tuple, tuple[dict, list]] = {}
    for tr in trials:
        values = {k: tr[1][k] for k in keys}
        out.setdefault(tuple(json.dumps(v) for v in values.values()), (values, []))[1].append(tr)
    return list(out.values())


def _members_file(s: Search, folder: Path, trials: list) -> Path:
    """The group's members: each trial's seeds with its per-member values, its run folder."""
    rows = []
    for number, values, _ in trials:
        own = {MEMBER_KEYS[k]: v for k, v in values.items() if k in MEMBER_KEYS}
        rows += [{"seed": seed, "out": str(s.out / "trials" / f"t{number}"), **own}
                 for seed in trial_seeds(s.tune, number)]
    path = folder / "members.yaml"
    write_text(ensure_parent(path), yaml.safe_dump(rows, sort_keys=False))
    return path


def validation_evaluator(final_steps: int) -> Callable[[Built], object]:
    """The trials' learning curve: greedy rollouts on the validation reference (its own targets,
    reset seeds or excitation, ``evaluate.rollout.Evaluator``), in the final window only."""
    from mlddpg.envs.make import validation_warmup
    from mlddpg.evaluate.during_training import CurveEvaluator

    def make(b: Built):
        run, c = b.run, b.run.train
        inner = CurveEvaluator(run.spec.env, b.params, run.spec.obs_type, run.spec.seeds,
                               b.source.action_mean, b.source.action_std, c.gamma, c.saturation_bound,
                               workers=0, threads=EVALUATION_THREADS, reference="validation",
                               warmup=validation_warmup(run.spec.env, b.params))
        return FinalWindow(inner, c.steps - final_steps)

    return make


class FinalWindow:
    """An evaluator that evaluates only after learning step ``after`` (the final window)."""

    def __init__(self, inner, after: int):
        self.inner, self.after = inner, after

    def submit(self, step: int, actor, critic) -> None:
        if step > self.after:
            self.inner.submit(step, actor, critic)

    def results(self, wait: bool = False) -> list:
        return self.inner.results(wait)

    def close(self) -> None:
        self.inner.close()


def scores(s: Search, run: Path) -> dict:
    """A trial's validation score (``validation_score``) and, with ``tune.select: fqe``, its
    fitted Q evaluation on the ERD alone (``fqe_score``); ``score`` is the one selection uses."""
    out = {"validation": validation_score(run)}
    if s.tune.select == "fqe":
        out["fqe"] = fqe_score(s, run)
    return out | {"score": out[s.tune.select if s.tune.select == "fqe" else "validation"]}


def fqe_score(s: Search, run: Path) -> float:
    """The trial's final policy judged from the data alone: FQE's estimate of its discounted
    value of the ERD's episode starts (`mlddpg fqe`, no simulator: no truth rollouts), over its
    seeds; kept as the trial's fqe.json, so a resumed search reads it back."""
    from mlddpg.evaluate.fqe_run import fqe_run

    path = run / layout.FQE
    if path.is_file():
        doc = json.loads(path.read_text())
    else:
        doc = fqe_run(run, s.params, dataclasses.replace(s.params.fqe, truth_episodes=0))
    return float(doc["policies"][-1]["value_mean"])


def validation_score(run: Path) -> float:
    """A trial's validation score: the mean raw return of its validation evaluations (the
    final window), over its seeds."""
    from mlddpg.runs.curve import CURVE_COLUMNS, read_rows

    return float(np.mean(read_rows(run / layout.CURVE)[:, 2 + CURVE_COLUMNS.index("return")]))


def _model(s: Search, gp: Params, folder: Path, seeds: list[int]) -> Path | None:
    """ML-DDPG's layer 1 for a group: the model pre-trained on the group's seeds with its
    network (``pretrain.*`` stay the params file's, the paper's), once (kept beside the group)."""
    if algorithm(s.defaults.algo).layer1 != "pretrained":
        return None
    from mlddpg.build.pretrain_command import PretrainRequest, pretrain_plan, run_pretrain

    path = folder / "model.pt"
    if not path.is_file():
        req = PretrainRequest(data=s.data, obs=s.defaults.obs, size=s.defaults.size,
                              seeds=",".join(map(str, seeds)), out=path)
        run_pretrain(gp, pretrain_plan(gp, req))
    return path


def train_group(s: Search, r: int, g: int, values: dict, trials: list) -> None:
    """One group of round r: its trials' seeds as members of one batched run (the group's
    values of the graph's keys in its params), scored on the validation reference; a group
    whose trials all finished is skipped, one that was running resumes from its checkpoint."""
    if all((s.out / "trials" / f"t{n}" / layout.RUN).is_file() for n, _, _ in trials):
        return
    folder = s.out / "batches" / f"r{r}-g{g}"
    gp = with_values(dataclasses.replace(s.params, train=s.train), values)
    seeds = [seed for n, _, _ in trials for seed in trial_seeds(s.tune, n)]
    model = _model(s, gp, folder, seeds)
    batch = members_built(gp, s.defaults, gp.train, _members_file(s, folder, trials), s.data,
                          folder / "batch", None, False, model)
    train_batch(batch, Resume(resume=True), force=True,
                evaluator=validation_evaluator(s.params.report.final_steps))


def train_groups(s: Search, r: int, groups: list, progress=None) -> None:
    """Round r's groups, ``tune.workers`` at a time (each a process on the engine rule's one
    thread; one group, or one worker: here). What a group learns does not depend on where it
    ran or which ran beside it."""
    for g, (_, group) in enumerate(groups):
        if progress is not None:
            progress(f"round {r + 1}/{s.tune.rounds}, group {g + 1}: trials "
                     + ", ".join(str(t[0]) for t in group))
    if s.tune.workers == 1 or len(groups) == 1:
        for g, (values, group) in enumerate(groups):
            train_group(s, r, g, values, group)
        return
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(min(s.tune.workers, len(groups)), mp_context=mp.get_context("spawn")) as pool:
        for f in [pool.submit(train_group, s, r, g, values, group)
                  for g, (values, group) in enumerate(groups)]:
            f.result()


def run_search(s: Search, resume: bool, progress: Callable[[str], None] | None = None) -> dict:
    """The whole search, round by round (``tune_search``); returns the best trial."""
    optuna = optuna_module()
    study = _study(optuna, s, resume)
    keys = graph_keys(s.dims)
    rows = []
    for r, n in enumerate(s.tune.round_sizes()):
        trials = _round_trials(optuna, study, s, r, n)
        train_groups(s, r, _groups(trials, keys), progress)
        for number, values, told in trials:
            row = {"round": r, "trial": number, **values} | scores(s, s.out / "trials" / f"t{number}")
            if told is None:
                study.tell(number, row["score"])
            rows.append(row)
    return write_outputs(s, rows)


def _measures(rows: list[dict]) -> list[str]:
    """The score columns of trials.csv: validation, fqe (with ``--select fqe``), score."""
    return [k for k in ("validation", "fqe", "score") if k in rows[0]]


def write_outputs(s: Search, rows: list[dict]) -> dict:
    """trials.csv (one row per trial: round, values, scores; no times), best.yaml (the params
    file with the best trial's values written in) and report.md; returns the best trial's row
    (ties: the earlier trial)."""
    keys, measures = [d.key for d in s.dims], _measures(rows)
    lines = [",".join(["round", "trial", *keys, *measures])]
    lines += [",".join([str(row[k]) for k in ["round", "trial", *keys]]
                       + [f"{row[m]:.8g}" for m in measures]) for row in rows]
    write_text(ensure_parent(s.out / TRIALS), "\n".join(lines) + "\n")
    best = max(rows, key=lambda row: (row["score"], -row["trial"]))
    write_text(s.out / BEST, best_params_yaml(s, {k: best[k] for k in keys}))
    write_text(s.out / REPORT, report_md(s, rows, best))
    return best


def rank_correlation(x, y) -> float | None:
    """Spearman's rank correlation (average ranks for ties); None below 3 values or where
    either side is constant."""
    def ranks(v: np.ndarray) -> np.ndarray:
        order = np.argsort(v, kind="stable")
        r = np.empty(len(v))
        r[order] = np.arange(len(v), dtype=float)
        for value in np.unique(v):
            r[v == value] = r[v == value].mean()
        return r

    x, y = np.asarray(x, float), np.asarray(y, float)
    if len(x) < 3 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return None
    return float(np.corrcoef(ranks(x), ranks(y))[0, 1])


def best_params_yaml(s: Search, values: dict) -> str:
    """The params file in effect (its every section) with ``values`` written in: `mlddpg train
    --params best.yaml` trains the winner and nothing else changes."""
    raw = yaml.safe_load(s.source.read_text()) if s.source is not None and s.source.is_file() else {}
    raw = raw or {}
    for key, v in values.items():
        section, _, name = key.partition(".")
        raw.setdefault(section, {})[name] = v
    head = (f"# mlddpg tune: the best trial's values ({', '.join(f'{k} = {v}' for k, v in values.items())})"
            f" written into {s.source or 'the built-in defaults'}\n")
    return head + yaml.safe_dump(raw, sort_keys=False)


def report_md(s: Search, rows: list[dict], best: dict) -> str:
    """The search's report: its budget, the best trial beside the params file's values, and
    every trial by score."""
    keys = [d.key for d in s.dims]
    t = s.tune
    out = [f"# mlddpg tune: {s.defaults.algo} ({s.train.learner}) on o_{s.defaults.obs}, "
           f"{s.defaults.size:,} transitions of {s.data}", "",
           f"Budget: {t.trials} trials in {t.rounds} rounds, {t.seeds_per_trial} seed(s) per trial, "
           f"{s.train.steps:,} learning steps each; TPE (Optuna) seeded {t.sampler_seed}. A trial's "
           f"score is its mean raw return on the validation reference over the final "
           f"{s.params.report.final_steps:,} steps, over its seeds.", "",
           "| key | best trial | params file |", "| --- | --- | --- |"]
    for k in keys:
        section, _, name = k.partition(".")
        out.append(f"| {k} | {best[k]} | {getattr(getattr(s.params, section), name)} |")
    out += ["", f"Best: trial {best['trial']} (round {best['round']}), score {best['score']:.2f}."]
    if "fqe" in rows[0]:
        rho = rank_correlation([r["fqe"] for r in rows], [r["validation"] for r in rows])
        out += ["", "Selected by fitted Q evaluation on the ERD alone (the score); the validation "
                f"return beside it. Spearman's rank correlation of the two over the {len(rows)} "
                f"trials: {'n/a' if rho is None else f'{rho:.3f}'} (n = {len(rows)}, no interval)."]
    measures = _measures(rows)
    out += ["", "| trial | round | " + " | ".join(keys + measures) + " |",
            "| --- | --- | " + " | ".join("---" for _ in keys + measures) + " |"]
    for row in sorted(rows, key=lambda x: (-x["score"], x["trial"])):
        out.append(f"| {row['trial']} | {row['round']} | " + " | ".join(str(row[k]) for k in keys)
                   + "".join(f" | {row[m]:.2f}" for m in measures) + " |")
    return "\n".join(out) + "\n"
