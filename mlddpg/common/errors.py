"""Errors a user can cause. The CLI prints them as one line and exits with code 2."""


class UserError(Exception):
    """Bad input: a parameter, a path, a data file. The message is one self-contained line."""


class ConfigError(UserError):
    """params.yaml (or an override) has an unknown key, a wrong type or a value out of range."""


class DataError(UserError):
    """A data file (ERD, model, run) is missing, truncated, foreign or inconsistent."""


class SimulationError(RuntimeError):
    """A physics simulation became unstable (MuJoCo warning counters or non-finite state)."""


class TrainingDiverged(RuntimeError):
    """A loss became NaN or infinite; the message names the seed and the learning step."""


class WriteFailed(RuntimeError):
    """A file could not be written (a full disk, a file-size limit); the file it would have
    replaced is untouched. The CLI prints one line and exits with code 1."""


class Interrupted(Exception):
    """SIGINT or SIGTERM stopped a training run after it wrote a checkpoint at ``step``."""

    def __init__(self, step: int, signum: int):
        super().__init__(f"checkpoint at step {step}: --resume continues")
        self.step, self.signum = step, signum
