"""The observation types, defined once: what every ERD stores and what a network may learn from.

``unrelated`` and ``redundant`` are the paper's o_unrelated and o_redundant (Sec. IV); an ERD
holds both for every transition. ``state`` (the plant's internal state) is a control input,
recorded in every ERD as ``state``/``next_state``.
"""

from __future__ import annotations

from collections.abc import Iterable

from mlddpg.common.errors import ConfigError

OBS_TYPES = ("unrelated", "redundant")      # stored in every ERD
INPUT_TYPES = (*OBS_TYPES, "state")          # what the networks may learn from ("state": a control)


def check(obs: str, where: str, allowed: tuple[str, ...] = INPUT_TYPES) -> str:
    """``obs`` if it is one of ``allowed``; else one line naming ``where`` it came from."""
    if obs not in allowed:
        raise ConfigError(f"unknown {where} {obs!r}; choose one of {', '.join(allowed)}")
    return obs


def check_all(values: Iterable[str], where: str, allowed: tuple[str, ...] = INPUT_TYPES) -> None:
    for obs in values:
        check(obs, where, allowed)
