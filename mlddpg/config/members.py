"""Members of a batched run (`mlddpg train --members FILE`): each member is a seed, optionally
its own ERD prefix size, its own run folder and its own values of the hyperparameters that do not change
the update's graph. What changes the graph (network shapes, batch-norm placement,
`td3.policy_delay`, the learner, the layer-1 mode, the batch size) is shared by every member of
a batch and stays in the params file.

The file is a YAML list, one mapping per member:

    - {seed: 0}
    - {seed: 1, actor_lr: 3.0e-4, tau: 0.005}
    - {seed: 2, size: 15000, td3bc_alpha: 5.0, out: data/runs/trial-2}

Every value is checked as params.yaml's is (type, then range, by the config section it belongs
to); an error names the member and the key.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import yaml

from mlddpg.common.errors import ConfigError
from mlddpg.common.schema import build
from mlddpg.config.learners import TD3BCConfig, TD3Config
from mlddpg.config.member_keys import VALUES
from mlddpg.config.params import NetworkConfig, Params, TrainConfig


@dataclass(frozen=True)
class Member:
    """One member: its seed, its ERD prefix (None: the run's) and its values (None: the params
    file's)."""

    seed: int
    size: int | None = None
    actor_lr: float | None = None
    critic_lr: float | None = None
    tau: float | None = None
    critic_l2: float | None = None
    saturation_weight: float | None = None
    td3_target_noise: float | None = None
    td3_noise_clip: float | None = None
    td3bc_alpha: float | None = None
    out: str | None = None   # its run folder (None: train.out filled with its size): members
                             # with one folder form one run, so they share size and values

    def given(self) -> dict:
        """The values this member sets (by member key)."""
        return {k: getattr(self, k) for k in VALUES if getattr(self, k) is not None}


MEMBER_KEYS = frozenset(f.name for f in dataclasses.fields(Member))


def _shared(key: str) -> str | None:
    """The params key of a setting every member of a batch shares (``policy_delay`` or
    ``td3_policy_delay`` -> ``td3.policy_delay``), None where no section has it."""
    for section, cls in (("train", TrainConfig), ("network", NetworkConfig), ("td3", TD3Config),
                         ("td3bc", TD3BCConfig)):
        names = {f.name for f in dataclasses.fields(cls)}
        name = key.removeprefix(f"{section}_")
        if name in names:
            return f"{section}.{name}"
    return None


def checked(m: Member, p: Params, where: str) -> Member:
    """``m`` with its values validated by the config sections they belong to (``settings``: the
    range checks of params.yaml; an error names ``where``.key)."""
    if m.seed < 0:
        raise ConfigError(f"{where}.seed must be >= 0, got {m.seed}")
    if m.size is not None and m.size <= 0:
        raise ConfigError(f"{where}.size must be > 0, got {m.size}")
    try:
        settings(m, p)
    except ConfigError as exc:
        message = str(exc)
        for key in m.given():
            message = message.replace(".".join(VALUES[key]), f"{where}.{key}")
        raise ConfigError(message) from None
    return m


def parse_members(raw, p: Params, source: str = "members") -> tuple[Member, ...]:
    """Members from a YAML list (``load_members``'s content), each checked."""
    if not isinstance(raw, list) or not raw:
        raise ConfigError(f"{source} must be a non-empty YAML list of members (each a mapping with a seed)")
    out = []
    for i, entry in enumerate(raw):
        where = f"{source}[{i}]"
        if not isinstance(entry, dict):
            raise ConfigError(f"{where} must be a mapping (seed and values), got {type(entry).__name__}")
        for key in entry:
            if key not in MEMBER_KEYS:
                shared = _shared(key)
                if shared is not None:
                    raise ConfigError(f"{where}.{key}: {shared} is shared by every member of a batch; "
                                      "set it in the params file (a member sets seed, size, out, "
                                      f"{', '.join(VALUES)})")
        out.append(checked(build(Member, entry, where), p, where))
    return tuple(out)


def load_members(path: str | Path, p: Params) -> tuple[Member, ...]:
    """The members file at ``path``, read and checked."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"members file {path} does not exist")
    try:
        raw = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ConfigError(f"members file {path} is not valid YAML: {str(exc).splitlines()[0]}") from None
    return parse_members(raw, p, str(path))


def within(members: tuple[Member, ...], erd_size: int, where: str = "members",
           default: int | None = None) -> None:
    """Every member's prefix (its own ``size``, else ``default``: --size or
    train_defaults.size) fits the ERD of ``erd_size`` transitions."""
    for i, m in enumerate(members):
        size = m.size or default
        if size is not None and size > erd_size:
            own = f"{where}[{i}].size {size}" if m.size else f"{where}[{i}] has no size; the default {size}"
            raise ConfigError(f"{own} is larger than the ERD ({erd_size} transitions)")


def settings(m: Member, p: Params) -> tuple[TrainConfig, TD3Config, TD3BCConfig]:
    """The train, td3 and td3bc settings member ``m`` learns with: the params file's with its
    own values on top."""
    by_section: dict[str, dict] = {"train": {}, "td3": {}, "td3bc": {}}
    for key, value in m.given().items():
        section, name = VALUES[key]
        by_section[section][name] = value
    return tuple(dataclasses.replace(getattr(p, s), **v) for s, v in by_section.items())
