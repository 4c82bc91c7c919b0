"""Atomic file writes: write a temporary file beside the target, fsync, then rename.

A crash at any point leaves either the old file or none, never a half-written one that looks
complete.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO

from mlddpg.common.errors import UserError, WriteFailed

_UMASK = os.umask(0)
os.umask(_UMASK)


def ensure_parent(path: str | Path) -> Path:
    """Create the parent folder of ``path`` or fail with one clear line."""
    p = Path(path)
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UserError(f"cannot create folder {p.parent}: {exc.strerror or exc}") from None
    if p.is_dir():
        raise UserError(f"output path {p} is a folder")
    return p


@contextlib.contextmanager
def atomic_open(path: str | Path, mode: str = "wb", keep_previous: str | Path | None = None
                ) -> Iterator[IO]:
    """Open a temporary file for writing; on success it replaces ``path`` atomically (the file
    it replaces moved to ``keep_previous`` first, where given). A write that fails (a full
    disk, a file-size limit) is one ``WriteFailed`` line; ``path`` is then untouched and the
    temporary file gone."""
    p = ensure_parent(path)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
    except OSError as exc:
        raise UserError(f"cannot write {p}: {exc.strerror or exc}") from None
    try:
        with os.fdopen(fd, mode) as f:
            yield f
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp makes 0600; give the usual permissions
        if keep_previous is not None and p.exists():
            os.replace(p, keep_previous)
        os.replace(tmp, p)
        _sync_folder(p.parent)  # the renames themselves survive a crash of the machine
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            kept = "the file it would replace is untouched" if p.exists() or keep_previous is None \
                else f"the file it replaces is {keep_previous}"
            raise WriteFailed(f"cannot write {p}: {exc.strerror or exc}; {kept}") from None
        raise


def _sync_folder(folder: Path) -> None:
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def save_torch(obj, path: str | Path, keep_previous: str | Path | None = None) -> None:
    """torch.save, atomically (serialised in memory first, then written and renamed)."""
    import io

    import torch

    buf = io.BytesIO()
    torch.save(obj, buf)
    with atomic_open(path, keep_previous=keep_previous) as f:
        f.write(buf.getvalue())


def checksum(obj) -> str:
    """SHA-256 of a file's content as loaded (tensors, arrays, numbers, strings, nested dicts
    and lists), independent of how the container serialised it: what a loaded checkpoint is
    checked against."""
    import hashlib

    import numpy as np

    h = hashlib.sha256()

    def feed(x) -> None:
        if isinstance(x, dict):
            h.update(b"{")
            for k in sorted(x, key=str):
                feed(str(k))
                feed(x[k])
            h.update(b"}")
        elif isinstance(x, (list, tuple)):
            h.update(b"[")
            for v in x:
                feed(v)
            h.update(b"]")
        elif hasattr(x, "detach"):  # a torch tensor
            feed(x.detach().cpu().contiguous().numpy())
        elif isinstance(x, np.ndarray):
            h.update(f"a{x.dtype}{x.shape}".encode())
            h.update(np.ascontiguousarray(x).tobytes())
        else:
            h.update(f"{type(x).__name__}:{x!r};".encode())

    feed(obj)
    return h.hexdigest()


def read_torch(path: Path, what: str, fmt: str, version: int, advice: str) -> dict:
    """A file ``save_torch`` wrote with ``format`` ``fmt`` and ``version`` (files without one
    are version 1); anything else is one DataError line naming ``what`` and the version."""
    import torch

    from mlddpg.common.errors import DataError

    try:
        blob = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # truncated or foreign file: torch raises many kinds
        raise DataError(f"{path}: unreadable {what}: {str(exc).splitlines()[0][:200]}") from None
    if not isinstance(blob, dict) or blob.get("format") != fmt:
        raise DataError(f"{path}: not an mlddpg {what}")
    got = blob.get("version", 1)
    if got != version:
        raise DataError(f"{path}: {what.split()[0]} format version {got}; this mlddpg reads version "
                        f"{version} ({advice})")
    return blob


def write_text(path: str | Path, text: str) -> None:
    with atomic_open(path, "w") as f:
        f.write(text)
