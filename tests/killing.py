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
