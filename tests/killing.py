"""A training run killed mid-way, for the kill-and-resume tests: the progress callback raises
``Kill`` once the run has taken ``steps`` learning steps."""


class Kill(Exception):
    pass


def kill_after(steps: int):
    done = [0]

    def progress(n: int, ret) -> None:
        done[0] += n
        if done[0] == steps:
            raise Kill

    return progress


def ctrl_c_default() -> None:
    """A child's ``preexec_fn``: SIGINT back to its default action, so that a child started
    from a shell that ignores it (a background job) still takes Ctrl-C as the tests send it."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)
