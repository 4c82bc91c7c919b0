"""MuJoCo's repeated warnings, each shown once with a count.

MuJoCo's compiler prints its warnings from C straight to the process's standard error (a
Gymnasium MuJoCo env built from an XML with ``settotalmass`` prints one per env made: about 25
per HalfCheetah-v5 command, burying the result line). ``deduplicated`` catches that output at
the file-descriptor level while an env is made, writes each distinct line to stderr the first
time, and counts the rest; at exit one line per repeated warning says how often it came.
"""

from __future__ import annotations

import atexit
import contextlib
import ctypes
import os
import sys
import tempfile
from collections import Counter

_SEEN: Counter[str] = Counter()


def _flush_c_stdio() -> None:
    """Flush the C library's stdio buffers (MuJoCo's printf output sits there until then)."""
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL(None).fflush(None)


def _report() -> None:
    for line, n in _SEEN.items():
        if n > 1:
            sys.stderr.write(f"(the MuJoCo warning \"{line[:60]}...\" came {n} times; shown once)\n")


atexit.register(_report)


def emit(text: str) -> list[str]:
    """Count each non-empty line of ``text``; write the ones not seen before to stderr; return
    those."""
    new = []
    for line in (x.strip() for x in text.splitlines()):
        if line:
            if not _SEEN[line]:
                new.append(line)
            _SEEN[line] += 1
    for line in new:
        sys.stderr.write(line + "\n")
    return new


@contextlib.contextmanager
def deduplicated(fd: int = 2):
    """Inside, what the process writes to ``fd`` (C code included) goes through ``emit``."""
    sys.stdout.flush()
    sys.stderr.flush()
    _flush_c_stdio()
    saved = os.dup(fd)
    with tempfile.TemporaryFile() as buf:
        os.dup2(buf.fileno(), fd)
        try:
            yield
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            _flush_c_stdio()
            os.dup2(saved, fd)
            os.close(saved)
            buf.seek(0)
            emit(buf.read().decode(errors="replace"))
