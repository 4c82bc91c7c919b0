"""Rerun recordings of evaluation episodes (the only module that imports rerun).

One recording holds every seed of a run under ``seed_<k>/``; timelines ``step`` (control
step) and ``time`` (seconds). Per seed:

- ``arm``: 2-D drawing of the plant (``arm/links``) and its reference point (``arm/reference``);
- the plant's time series (for the 2-link arm ``joints/angle``, ``joints/velocity``, ``tip/x``
  and ``tip/y`` beside the reference);
- ``action``: the actor's outputs in the scaled space beside the saturation bound +-b;
- ``control``: what reached the plant (unscaled, clipped); ``reward``;
- ``learned_state``: the first-layer output s_t, one series per unit.

The default blueprint opens on seed 0's arm view beside its time series.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from mlddpg.common.atomic import ensure_parent
from mlddpg.common.errors import UserError
from mlddpg.evaluate.probe import pca_2d


def _index(steps: np.ndarray, dt: float) -> list:
    return [rr.TimeColumn("step", sequence=steps), rr.TimeColumn("time", duration=steps * dt)]


def _series(rec: rr.RecordingStream, path: str, names: Sequence[str], values: np.ndarray,
            steps: np.ndarray, dt: float) -> None:
    values = np.asarray(values, dtype=np.float64).reshape(len(steps), -1)
    rec.log(path, rr.SeriesLines(names=list(names)), static=True)
    rec.send_columns(path, indexes=_index(steps, dt),
                     columns=rr.Scalars.columns(scalars=values.reshape(-1)).partition(
                         [values.shape[1]] * len(steps)))


def _blueprint(seed_path: str, series: Sequence[str], drawing: bool) -> rrb.Blueprint:
    """The plant's drawing and the learned state's PCA projection beside the time series (no
    drawing for a plant without one): scrub through time to see both move together."""
    plots = rrb.Vertical(*[rrb.TimeSeriesView(origin=f"{seed_path}/{name}", name=name)
                           for name in series])
    pca = rrb.Spatial2DView(origin=f"{seed_path}/learned_state_pca", name="learned state (PCA)")
    views = [rrb.Vertical(rrb.Spatial2DView(origin=f"{seed_path}/arm", name="arm"), pca)] \
        if drawing else [pca]
    return rrb.Blueprint(rrb.Horizontal(*views, plots, column_shares=[2, 3]), collapse_panels=True)


def write(path: str | Path, episodes: Sequence[tuple[str, object]], task, seeds: Sequence[int],
          bound: float, recording_id: str = "mlddpg-eval") -> Path:
    """Write one ``.rrd`` with every seed's episode; atomic (temp file, then rename).

    ``episodes``: (entity prefix, ``evaluate.rollout.Rollout``) pairs, the first with prefix "" (the
    octopus adds its generalisation test as "generalisation/"); ``task`` supplies ``series``,
    ``drawing`` and ``control_dt`` for the plant.
    """
    path = Path(path)
    ensure_parent(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    rec = rr.RecordingStream("mlddpg", recording_id=recording_id)
    rec.set_log_time_enabled(False)
    first = episodes[0][1].state[0, :2]
    views = [*task.series(first), "action", "reward"]
    drawn = task.drawing(first) is not None
    try:
        try:
            rec.save(tmp, default_blueprint=_blueprint(f"seed_{seeds[0]}", views, drawn))
        except Exception as exc:  # rerun reports unwritable paths with its own exception types
            raise UserError(f"cannot write the recording {path}: {exc}") from None
        dt = task.control_dt
        for k, seed, (prefix, roll) in ((k, s, e) for e in episodes for k, s in enumerate(seeds)):
            n = int(roll.valid[k].sum())
            root = f"{prefix}seed_{seed}"
            s_steps, a_steps = np.arange(n + 1), np.arange(n)
            for name, (names, values, steps) in roll.time_series(k, task, bound).items():
                _series(rec, f"{root}/{name}", names, values, steps, dt)
            if roll.features is not None:
                xy = pca_2d(roll.features[k, :n].astype(np.float64))
                rec.send_columns(f"{root}/learned_state_pca", indexes=_index(a_steps, dt),
                                 columns=rr.Points2D.columns(positions=xy).partition([1] * n))
            if not drawn:
                continue
            links, ref = task.drawing(roll.state[k, : n + 1])
            rec.send_columns(f"{root}/arm/links", indexes=_index(s_steps, dt),
                             columns=rr.LineStrips2D.columns(strips=[[seg] for seg in links]))
            rec.send_columns(f"{root}/arm/reference", indexes=_index(s_steps, dt),
                             columns=rr.Points2D.columns(positions=ref).partition([1] * (n + 1)))
        rec.disconnect()
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


def viewer_command(path: str | Path, web_port: int, grpc_port: int, bind: str) -> list[str]:
    """The pinned rerun-sdk's own viewer binary serving ``path`` in its web viewer over HTTP on
    ``web_port``; the page reads the recording from a gRPC server on ``grpc_port``. (The binary
    itself, not ``python -m rerun_cli``: that wrapper would leave it running when stopped.)"""
    import importlib.util

    where = importlib.util.find_spec("rerun_cli").submodule_search_locations[0]
    return [str(Path(where) / "rerun"), "--serve-web", str(path), "--bind", bind,
            "--web-viewer-port", str(web_port), "--port", str(grpc_port)]


def viewer_url(host: str, web_port: int, grpc_port: int) -> str:
    """The address to open: the web viewer's page, told where its gRPC server is (an IPv6
    literal in brackets)."""
    from urllib.parse import quote

    host = f"[{host}]" if ":" in host else host
    return f"http://{host}:{web_port}/?url=" + quote(f"rerun+http://{host}:{grpc_port}/proxy", safe="")
