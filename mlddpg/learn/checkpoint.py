"""checkpoint.pt, a training run's resumable state: writer and reader, two generations.

The newest checkpoint is ``checkpoint.pt``; writing a new one moves it to
``checkpoint.prev.pt`` first (after the new one is on disk), so a crash or a full disk at any
point leaves at least one good generation; a run that completes keeps its final checkpoint
only. Each carries a SHA-256 of its content as loaded
(``common.atomic.checksum``): a torn or corrupted newest checkpoint makes a resume fall back
to the previous one. Each also records the package version and a hash of the learning code
that wrote it (the caller's ``code``); a resume with other code is refused unless allowed.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from mlddpg.common.atomic import checksum, read_torch, save_torch
from mlddpg.common.errors import DataError
from mlddpg.runs import layout

CHECKPOINT_FORMAT, CHECKPOINT_VERSION = "mlddpg-checkpoint", 2
NEWEST, PREVIOUS = layout.CHECKPOINT, layout.PREVIOUS_CHECKPOINT


class Damaged(DataError):
    """A checkpoint that cannot be read back as written (torn, truncated, bytes flipped)."""


def exists(out: Path) -> bool:
    return (out / NEWEST).exists() or (out / PREVIOUS).exists()


def finish(out: Path) -> None:
    """A complete run keeps its final checkpoint only: the previous generation served while it
    ran (a stage's declared outputs are the run's files, which DVC removes before a rerun)."""
    (out / PREVIOUS).unlink(missing_ok=True)


def save(out: Path, blob: dict) -> None:
    """Write ``blob`` (format, version and checksum added) as the newest generation."""
    blob = {"format": CHECKPOINT_FORMAT, "version": CHECKPOINT_VERSION} | blob
    save_torch(blob | {"checksum": checksum(blob)}, out / NEWEST, keep_previous=out / PREVIOUS)


RESUME_FREE = ("threads", "eval_workers")  # train settings a resume may change: how, not what


def same_run(stored: dict | None, identity: dict) -> bool:
    """Whether a checkpoint's identity is this run's, leaving out the train settings that
    change how, not what, it computes (a resume reuses the checkpoint's engine and threads)."""
    def what(d: dict) -> dict:
        return d | {"train": {k: v for k, v in d.get("train", {}).items() if k not in RESUME_FREE}}
    return stored is not None and what(stored) == what(identity)


def _read(path: Path, identity: dict) -> dict:
    if not path.is_file():
        raise Damaged(f"{path}: missing")
    try:
        ck = read_torch(path, "checkpoint", CHECKPOINT_FORMAT, CHECKPOINT_VERSION,
                        "start the run again")
    except DataError as exc:
        raise Damaged(str(exc)) from None
    stored = ck.pop("checksum", None)  # checkpoints written before checksums have none
    if stored is not None and stored != checksum(ck):
        raise Damaged(f"{path}: content does not match its checksum (damaged)")
    if not same_run(ck.get("identity"), identity):
        raise DataError(f"{path}: checkpoint belongs to a different run configuration")
    return ck


def _check_code(path: Path, ck: dict, code: dict | None, allow_change: bool) -> None:
    """A resume with other learning code than the checkpoint's is refused (``code`` None: the
    caller does not check)."""
    if code is None or allow_change or ck.get("code") == code:
        return
    old = ck.get("code") or {}
    was = (f"mlddpg {old.get('mlddpg_version', '?')}, code {old['code_sha256'][:12]}"
           if "code_sha256" in old else "code it did not record")
    raise DataError(f"{path} was written by {was}; this is mlddpg {code['mlddpg_version']}, code "
                    f"{code['code_sha256'][:12]}: --resume --allow-code-change continues anyway")


def load(out: Path, identity: dict, code: dict | None = None, allow_code_change: bool = False,
         notify: Callable[[str], None] | None = None) -> dict:
    """The newest good generation in run folder ``out``; falling back to the previous one is
    said through ``notify``. Both damaged is one DataError line."""
    newest, previous = out / NEWEST, out / PREVIOUS
    try:
        ck, path = _read(newest, identity), newest
    except Damaged as first:
        if not previous.is_file():
            raise DataError(f"{first}; there is no previous checkpoint (--force starts over)") from None
        try:
            ck, path = _read(previous, identity), previous
        except Damaged as second:
            raise DataError(f"both checkpoints are damaged: {first}; {second} (--force starts "
                            "over)") from None
        newest.unlink(missing_ok=True)  # the next save must not rotate it over the good one
        if notify is not None:
            notify(f"{newest} is damaged ({str(first).removeprefix(f'{newest}: ')}): resuming "
                   f"from the previous checkpoint, {previous.name} at step {ck['step']}")
    _check_code(path, ck, code, allow_code_change)
    return ck
