"""The search of `mlddpg tune` (params section ``tune``): its budget and its space.

``tune.space`` maps a dotted params key to a dimension: ``{low, high}`` (a float range, or an
int range where both are integers; ``log: true`` samples it on a log scale) or
``{choices: [...]}`` (a categorical). Every key must name a field of a params section and every
value it can take must pass that section's own checks (``check_space``); an error names the key.

What ``config.members`` makes per-member (``train.actor_lr``, ``critic_lr``, ``tau``,
``critic_l2``, ``saturation_weight``, ``td3.target_noise``, ``td3.noise_clip``,
``td3bc.alpha``) is searched inside one batch; every other key changes the learning step's
graph (``network.bn_placement``, ``td3.policy_delay``, ...), so trials that differ in one train
in batches of their own (``graph_keys``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Literal

from mlddpg.common.errors import ConfigError
from mlddpg.common.schema import build, to_dict
from mlddpg.config.member_keys import MEMBER_KEYS


@dataclass(frozen=True)
class Dimension:
    """One searched key: a range (``low``, ``high``, ``log``; ``integer`` where both ends are
    ints) or ``choices``."""

    key: str
    low: float | int | None = None
    high: float | int | None = None
    log: bool = False
    choices: tuple | None = None

    @property
    def integer(self) -> bool:
        return isinstance(self.low, int) and isinstance(self.high, int)

    @property
    def per_member(self) -> bool:
        """Searched inside a batch (a member's own value) rather than by batches of their own."""
        return self.key in MEMBER_KEYS

    def ends(self) -> tuple:
        """The values that bound what the dimension can take (each checked by its section)."""
        return self.choices if self.choices is not None else (self.low, self.high)


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def dimension(key: str, raw) -> Dimension:
    """One entry of ``tune.space``, its shape checked (``check_space`` checks its values)."""
    where = f"tune.space.{key}"
    if not isinstance(raw, dict):
        raise ConfigError(f"{where} must be a mapping: {{low, high[, log]}} or {{choices: [...]}}")
    unknown = set(raw) - {"low", "high", "log", "choices"}
    if unknown:
        raise ConfigError(f"{where}: unknown field(s) {', '.join(sorted(unknown))} "
                          "(a range has low, high, log; a categorical has choices)")
    if "choices" in raw:
        if set(raw) != {"choices"}:
            raise ConfigError(f"{where}: a categorical has choices only, not low/high/log")
        if not isinstance(raw["choices"], list) or not raw["choices"]:
            raise ConfigError(f"{where}.choices must be a non-empty list")
        return Dimension(key, choices=tuple(raw["choices"]))
    low, high, log = raw.get("low"), raw.get("high"), raw.get("log", False)
    if not (_number(low) and _number(high)):
        raise ConfigError(f"{where} needs numbers low and high (or choices), got {low!r} and {high!r}")
    if not isinstance(log, bool):
        raise ConfigError(f"{where}.log must be true or false, got {log!r}")
    if not low < high:
        raise ConfigError(f"{where}: the range {low} .. {high} is empty or inverted (low must be < high)")
    if log and low <= 0:
        raise ConfigError(f"{where}: a log range must lie above 0, got low {low}")
    return Dimension(key, low, high, log)


@dataclass(frozen=True)
class TuneConfig:
    """`mlddpg tune`'s budget (the same for every algorithm it compares) and its space."""

    trials: int = 48              # [ours] trials per search in all
    rounds: int = 4               # [ours] round r asks trials / rounds (the remainder in the last)
    seeds_per_trial: int = 1      # [ours]
    first_seed: int = 1000        # [ours] trial t's seeds start at first_seed + t * seeds_per_trial
    sampler_seed: int = 0         # [ours] the TPE sampler's seed
    select: Literal["rollout", "fqe"] = "rollout"
    workers: int = 2              # [ours] groups trained at a time, each in a process of one thread
    space: dict = field(default_factory=dict, hash=False)  # key -> range or choices (module doc)
    out: str = "data/tune/{env}-{obs}-{size}-{algo}{learner}"

    def __post_init__(self) -> None:
        for name in ("trials", "rounds", "seeds_per_trial", "workers"):
            if getattr(self, name) < 1:
                raise ConfigError(f"tune.{name} must be >= 1, got {getattr(self, name)}")
        if self.rounds > self.trials:
            raise ConfigError(f"tune.rounds ({self.rounds}) must be at most tune.trials ({self.trials})")
        if self.first_seed < 0:
            raise ConfigError(f"tune.first_seed must be >= 0, got {self.first_seed}")
        if not isinstance(self.space, dict):
            raise ConfigError("tune.space must be a mapping of params keys to ranges or choices")
        for key, raw in self.space.items():
            dimension(key, raw)

    def dimensions(self) -> tuple[Dimension, ...]:
        return tuple(dimension(k, v) for k, v in self.space.items())

    def round_sizes(self) -> list[int]:
        """Trials asked in each round: trials // rounds, the remainder in the last."""
        each = self.trials // self.rounds
        return [each] * (self.rounds - 1) + [self.trials - each * (self.rounds - 1)]


def with_values(p, values: dict):
    """Params ``p`` with dotted keys set (each section's own checks run; an error names the
    key)."""
    by_section: dict[str, dict] = {}
    for key, v in values.items():
        section, _, name = key.partition(".")
        by_section.setdefault(section, {})[name] = v
    out = p
    for section, changes in by_section.items():
        cfg = getattr(out, section)
        raw = to_dict(cfg) | changes
        out = dataclasses.replace(out, **{section: build(type(cfg), raw, section)})
    return out


def check_space(p, dims: tuple[Dimension, ...]) -> None:
    """Every key names a field of a params section, and both ends of every range and every
    choice pass that section's checks (``with_values``)."""
    for d in dims:
        section, _, name = d.key.partition(".")
        cfg = getattr(p, section, None) if name else None
        if cfg is None or not dataclasses.is_dataclass(cfg) or name not in {
                f.name for f in dataclasses.fields(cfg)}:
            raise ConfigError(f"tune.space.{d.key}: no such params key (a dotted key such as "
                              "train.actor_lr or network.bn_placement)")
        for v in d.ends():
            try:
                with_values(p, {d.key: v})
            except ConfigError as exc:
                raise ConfigError(f"tune.space.{d.key}: {v!r} is not a value it can take ({exc})") from None


def graph_keys(dims: tuple[Dimension, ...]) -> tuple[str, ...]:
    """The searched keys that change the learning step's graph (trials that differ in one train
    in batches of their own)."""
    return tuple(d.key for d in dims if not d.per_member)
