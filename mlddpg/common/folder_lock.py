"""One writer per run folder: an OS file lock on the folder's empty ``.lock`` file.

The lock is a POSIX record lock (``fcntl``) that the kernel releases when its process ends,
however it ends (SIGKILL, a crash of the machine), so a lock left by a dead process never
blocks. A second process asking for a held folder gets one line naming the holder's process
id, read from the lock itself (``F_GETLK``). ``.lock`` is listed in ``.dvcignore``: it never
changes the hash of a folder DVC tracks.
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import os
import struct
from collections.abc import Iterator
from pathlib import Path

from mlddpg.common.errors import UserError

LOCK_NAME = ".lock"
_FLOCK = "hhqqi"  # struct flock on Linux: l_type, l_whence, l_start, l_len, l_pid
_HELD: dict[Path, int] = {}  # folders this process holds -> depth (POSIX locks are per process)


def holder(fd: int) -> int | None:
    """The process id holding a write lock on ``fd``'s file, None where the system says none."""
    try:
        got = fcntl.fcntl(fd, fcntl.F_GETLK, struct.pack(_FLOCK, fcntl.F_WRLCK, os.SEEK_SET, 0, 0, 0))
    except OSError:
        return None
    kind, *_, pid = struct.unpack(_FLOCK, got)
    return pid if kind != fcntl.F_UNLCK and pid > 0 else None


@contextlib.contextmanager
def hold(folder: str | Path, command: str) -> Iterator[Path]:
    """Hold ``folder``'s lock while the block runs (the folder is created if missing); a folder
    another process holds is one ``UserError`` line with that process's id. Nested holds of
    one folder by this process share one lock."""
    path = Path(folder).resolve()
    if path in _HELD:
        _HELD[path] += 1
        try:
            yield path
        finally:
            _HELD[path] -= 1
        return
    try:
        path.mkdir(parents=True, exist_ok=True)
        fd = os.open(path / LOCK_NAME, os.O_RDWR | os.O_CREAT, 0o666)
    except OSError as exc:
        raise UserError(f"cannot lock {folder}: {exc.strerror or exc}") from None
    try:
        try:
            fcntl.lockf(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            if exc.errno not in (errno.EACCES, errno.EAGAIN):
                raise UserError(f"cannot lock {folder}: {exc.strerror or exc}") from None
            pid = holder(fd)
            raise UserError(f"{folder} is in use by another mlddpg process (pid "
                            f"{pid if pid is not None else 'unknown'}): `mlddpg {command}` waits "
                            "for no one; let it finish or stop it first") from None
        _HELD[path] = 1
        try:
            yield path
        finally:
            del _HELD[path]
    finally:
        os.close(fd)  # releases the lock; the empty file stays (removing it would race)
