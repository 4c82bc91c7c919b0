"""SIGINT (Ctrl-C) and SIGTERM (what SLURM, Kubernetes and Ray send before SIGKILL) as a
request to stop at the next safe point, instead of an exception anywhere."""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from dataclasses import dataclass

SIGNALS = (signal.SIGINT, signal.SIGTERM)


@dataclass
class StopRequest:
    signum: int | None = None   # the first stop signal that arrived, None while none has


@contextlib.contextmanager
def deferred_stop() -> Iterator[StopRequest]:
    """While the block runs, SIGINT and SIGTERM only set ``StopRequest.signum``; the block
    decides where to stop. Outside the main thread (where Python delivers no signals) the
    request never fires."""
    request = StopRequest()
    if threading.current_thread() is not threading.main_thread():
        yield request
        return

    def note(signum, frame) -> None:
        if request.signum is None:
            request.signum = signum

    old = {s: signal.signal(s, note) for s in SIGNALS}
    try:
        yield request
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)
