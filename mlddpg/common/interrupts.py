"""Signals, handled in one place: SIGINT (Ctrl-C) and SIGTERM (what SLURM, Kubernetes and Ray
send before SIGKILL) as a request to stop at the next safe point, or passed on to a child.

Python delivers signals to the main thread only; elsewhere every helper here is a no-op.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass

SIGNALS = (signal.SIGINT, signal.SIGTERM)


@contextlib.contextmanager
def handling(signals: tuple[int, ...], handler: Callable) -> Iterator[None]:
    """``handler`` for ``signals`` while the block runs, the earlier handlers restored after."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = {s: signal.signal(s, handler) for s in signals}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)


@dataclass
class StopRequest:
    signum: int | None = None   # the first stop signal that arrived, None while none has


@contextlib.contextmanager
def deferred_stop(signals: tuple[int, ...] = SIGNALS) -> Iterator[StopRequest]:
    """While the block runs, ``signals`` only set ``StopRequest.signum``; the block decides
    where to stop."""
    request = StopRequest()

    def note(signum, frame) -> None:
        if request.signum is None:
            request.signum = signum

    with handling(signals, note):
        yield request
