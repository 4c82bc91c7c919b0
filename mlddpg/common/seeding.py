"""Every random stream of a run is derived from its seed and a stream name; nothing global.

Seed k of a batched run owns its streams outright, so its numbers do not depend on which
other seeds share the batch.
"""

from __future__ import annotations

import zlib

import numpy as np
import torch


def _key(stream: str) -> int:
    return zlib.crc32(stream.encode())


def seed_sequence(seed: int, stream: str) -> np.random.SeedSequence:
    return np.random.SeedSequence(entropy=seed, spawn_key=(_key(stream),))


def numpy_rng(seed: int, stream: str) -> np.random.Generator:
    return np.random.default_rng(seed_sequence(seed, stream))


def collection_streams(seed: int, obs_types: tuple[str, ...]) -> tuple[
        np.random.Generator, dict[str, np.random.Generator], np.random.Generator]:
    """The streams of making an ERD with ``seed`` (collecting it, or importing a Minari
    dataset): the task's draws (references, resets), each observation type's noise, the OU
    exploration. Children of ``SeedSequence(seed)`` in that order, which every ERD written so
    far used (a named-stream scheme would change their draws)."""
    task, noise, ou = np.random.SeedSequence(seed).spawn(3)
    noises = {k: np.random.default_rng(s) for k, s in zip(obs_types, noise.spawn(len(obs_types)))}
    return np.random.default_rng(task), noises, np.random.default_rng(ou)


def torch_generator(seed: int, stream: str) -> torch.Generator:
    g = torch.Generator()
    g.manual_seed(int(seed_sequence(seed, stream).generate_state(1, np.uint64)[0]) >> 1)
    return g


def parse_seeds(text: str) -> tuple[int, ...]:
    """'0-4' -> (0, 1, 2, 3, 4); '1,3,7' -> (1, 3, 7); '0-2,9' -> (0, 1, 2, 9)."""
    from mlddpg.common.errors import UserError

    out: list[int] = []
    try:
        for part in str(text).split(","):
            part = part.strip()
            if "-" in part[1:]:
                lo, hi = part.split("-", 1) if not part.startswith("-") else (part, "")
                lo_i, hi_i = int(lo), int(hi)
                if hi_i < lo_i:
                    raise ValueError
                out.extend(range(lo_i, hi_i + 1))
            else:
                out.append(int(part))
    except ValueError:
        raise UserError(f"bad --seeds {text!r}: use a range like 0-4 or a list like 0,2,5") from None
    if any(s < 0 for s in out) or len(set(out)) != len(out) or not out:
        raise UserError(f"bad --seeds {text!r}: seeds must be distinct and >= 0")
    return tuple(out)
