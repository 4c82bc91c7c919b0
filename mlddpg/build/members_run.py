"""`mlddpg train --members FILE`: one batched run of members (``config.members``), each with its
own seed, ERD prefix and values, trained as one batch in a batch folder and then written out
as one run folder per cell (the members that share a folder, so a size and values), each what
a run of those seeds writes: curve.csv, policy.pt (and the snapshots), run.json, which `mlddpg
eval`, `report` and `fqe` read as they read any run. Every choice here decides what a member
learns, so the train stages depend on this module (``mlddpg.pipeline.deps``)."""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import torch

import mlddpg
from mlddpg.build.inputs import load_prefix, pretrain_hint
from mlddpg.build.offline_run import Built, learner_settings, plant_of, run_fields
from mlddpg.build.training import prepare_run_folder, train_in
from mlddpg.common.errors import ConfigError, DataError, UserError
from mlddpg.common.schema import to_dict
from mlddpg.config.algorithms import algorithm
from mlddpg.config.members import Member, load_members, settings, within
from mlddpg.config.params import Params, TrainConfig, TrainDefaults
from mlddpg.config.plants import plant
from mlddpg.data.erd import ERD
from mlddpg.data.replay import MemberPrefixes
from mlddpg.envs.make import plant_config
from mlddpg.learn import engine as engines
from mlddpg.learn import layer1, pretrain, trainer
from mlddpg.learn.member_values import member_values
from mlddpg.learn.policy_file import save_members
from mlddpg.runs import layout
from mlddpg.runs.curve import write_members
from mlddpg.runs.spec import RunSpec, write_run_json


@dataclass(frozen=True)
class Cell:
    """The members that share one run folder (so one ERD prefix and one set of values)."""

    out: Path
    index: tuple[int, ...]   # their positions in the batch
    member: Member           # the first of them (its size and values are every one's)
    size: int
    model: Path | None       # the model file its layer 1 comes from (ML-DDPG)


@dataclass(frozen=True)
class Batch:
    built: Built
    cells: tuple[Cell, ...]
    out: Path                # the batch folder: its checkpoint, curve (by member) and run.json
    params: Params           # the params with the command line's train settings on top


def _cells(members: tuple[Member, ...], d: TrainDefaults, fields: Callable[[int], dict],
           model: Path | None, pretrained: bool) -> tuple[Cell, ...]:
    """Members grouped by run folder (``out``, else ``train.out`` filled with the size), in
    order of first appearance; members of one folder must agree on size and values."""
    groups: dict[Path, list[int]] = {}
    for i, m in enumerate(members):
        size = m.size or d.size
        groups.setdefault(Path(m.out or str(d.out).format(**fields(size))), []).append(i)
    cells = []
    for out, index in groups.items():
        first = members[index[0]]
        size = first.size or d.size
        for n, i in enumerate(index[1:], 1):
            if ((members[i].size or d.size), members[i].given()) != (size, first.given()):
                raise ConfigError(f"members {index[0]} and {i} share run folder {out} but differ in "
                                  "size or values: give each its own `out`")
            twin = next((j for j in index[:n] if members[j].seed == members[i].seed), None)
            if twin is not None:
                raise ConfigError(f"members {twin} and {i} are both seed {members[i].seed} in run "
                                  f"folder {out}: give each its own `out`")
        path = None
        if pretrained:
            path = Path(model or str(d.model).format(**fields(size)))
        cells.append(Cell(out, tuple(index), first, size, path))
    if model is not None and len({c.size for c in cells}) > 1:
        raise UserError("--model names one model file, but the members learn from several ERD "
                        "prefixes: leave it out (train_defaults.model names each size's)")
    return tuple(cells)


def _layer1(kind, whole: ERD, data: Path, cells: tuple[Cell, ...], members, obs: str, p: Params,
            objective: str) -> dict | None:
    """Each member's layer 1 (``learn.layer1``), from its cell's prefix and model file, in
    member order."""
    per_cell = []
    for cell in cells:
        if cell.model is not None and not cell.model.is_file():
            seeds = sorted({members[i].seed for c in cells if c.model == cell.model for i in c.index})
            raise DataError(f"{cell.model}: model file not found; " + pretrain_hint(
                cell.model, data, obs, cell.size, ",".join(map(str, seeds)), objective))
        req = layer1.Layer1Request(whole.prefix(cell.size), obs,
                                   tuple(members[i].seed for i in cell.index), p.network, cell.model,
                                   objective)
        per_cell.append(layer1.weights(kind, req))
    if per_cell[0] is None:
        return None
    where = sorted((i, c, j) for c, cell in enumerate(cells) for j, i in enumerate(cell.index))
    return {k: torch.cat([per_cell[c][k][j:j + 1] for _, c, j in where]) for k in per_cell[0]}


def _record(m: Member, p: Params) -> Params:
    """The params member ``m`` learns with (``config.members.settings``)."""
    t, d3, bc = settings(m, p)
    return dataclasses.replace(p, train=t, td3=d3, td3bc=bc)


def members_built(p: Params, d: TrainDefaults, c: TrainConfig, members_file: Path, data: Path,
                  out: Path | None, objective: str | None, allow_plant: bool,
                  model: Path | None = None) -> Batch:
    """The batch `mlddpg train --members FILE` trains: every member on its own prefix of the
    ERD ``data``, with its own values (``learn.member_values``), its layer 1 as its cell's."""
    p = dataclasses.replace(p, train=c)
    members = load_members(members_file, p)
    whole = load_prefix(data, None, p)
    within(members, whole.size, str(members_file), d.size)
    if c.layer1_mode == "auxiliary":
        raise UserError("--members trains a frozen layer 1 (train.layer1_mode: frozen); "
                        "--layer1-mode auxiliary runs one configuration (--seeds)")
    algo = algorithm(d.algo)
    objective = objective or (pretrain.model_objective(pretrain.load(model)) if model is not None
                              and Path(model).is_file() else p.pretrain.objective)
    env, pretrained = whole.meta["env"], algo.layer1 == "pretrained"
    named = objective if pretrained else None
    fields = lambda size: run_fields(env, d.obs, size, d.algo, named, c.learner, c.layer1_mode)  # noqa: E731
    cells = _cells(members, d, fields, model, pretrained)
    weights = _layer1(algo.layer1, whole, data, cells, members, d.obs, p, objective)
    run_params = plant_of(p, whole, data, allow_plant)
    sizes = [m.size or d.size for m in members]
    folder = {i: cell.out for cell in cells for i in cell.index}
    records = tuple({"seed": m.seed, "size": s, "out": str(folder[i]), **m.given()}
                    for i, (m, s) in enumerate(zip(members, sizes)))
    spec = RunSpec(env, d.algo, d.obs, tuple(m.seed for m in members), str(data), max(sizes),
                   None, named)
    run = trainer.Run(spec, c, p.network, to_dict(plant_config(run_params, plant(env).name)),
                      learner_settings=learner_settings(p, c.learner), members=records,
                      values=member_values([settings(m, p) for m in members]))
    source = MemberPrefixes.from_erd(whole, d.obs, sizes)
    built = Built(run, run_params, source, weights, fields(max(sizes)),
                  evaluation=whole.meta.get("evaluation", True))
    batch_out = Path(out) if out is not None else cells[0].out.parent / f".batch-{members_file.stem}"
    if any(batch_out.resolve() == cell.out.resolve() for cell in cells):
        raise UserError(f"--out {batch_out} is a member's run folder: the batch needs a folder of its own")
    return Batch(built, cells, batch_out, p)


def train_batch(b: Batch, how: trainer.Resume, progress=None, force: bool = False,
                evaluator: Callable[[Built], object] | None = None) -> None:
    """Train the batch in its folder, then write each cell's run folder from the batch's files.
    A cell folder holding an earlier run is replaced only with ``force`` (or ``--resume``,
    which rewrites what the batch wrote before). ``evaluator``: the learning curve's, for the
    batch's ``Built`` (default: the evaluation reference's, ``training.train_in``)."""
    for cell in b.cells:
        if (cell.out / layout.RUN).exists() and not (force or how.resume):
            raise UserError(f"{cell.out} holds a finished run: --force replaces it")
    train_in(b.built, b.out, how, progress=progress, force=force,
             **({} if evaluator is None else {"evaluator": evaluator}))
    write_cells(b)


def write_cells(b: Batch) -> None:
    """Each cell's run folder from the finished batch folder: its members' curve rows (as
    seeds), their final policy and snapshots (their weights bit for bit, their prefix's action
    scaling), and run.json last, as a run of those seeds records itself, with where it came
    from (``batch``)."""
    batch = json.loads((b.out / layout.RUN).read_text())
    engine = engines.Engine.from_dict(batch["engine"])
    members = b.built.run.members
    for cell in b.cells:
        prepare_run_folder(cell.out, resume=False, force=True)
        cp = _record(cell.member, b.params)
        spec = dataclasses.replace(b.built.run.spec, seeds=tuple(members[i]["seed"] for i in cell.index),
                                   size=cell.size, model=None if cell.model is None else str(cell.model))
        run = trainer.Run(spec, cp.train, cp.network, b.built.run.plant,
                          learner_settings=learner_settings(cp, cp.train.learner))
        record = run.record(engine)
        for snap in sorted((b.out / "policies").glob("step-*.pt")):
            save_members(snap, cell.index, cell.out / "policies" / snap.name, spec, record)
        save_members(b.out / layout.POLICY, cell.index, cell.out / layout.POLICY, spec, record)
        write_members(b.out / layout.CURVE, cell.out / layout.CURVE,
                      {i: members[i]["seed"] for i in cell.index})
        write_run_json(cell.out / layout.RUN, spec.as_dict() | record | {
            "status": "complete", "steps": batch["steps"], "learner": cp.train.learner,
            "mlddpg_version": mlddpg.__version__,
            "batch": {"folder": str(b.out), "members": list(cell.index)}})

