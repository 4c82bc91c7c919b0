"""The online study's table rows from a report's metrics.json (studies/online/online_table.py,
docs/results/online.md): per observation type the offline runs of every ERD size (the paper's
protocol), the online runs and offline learning on the online data (docs/method.md#learning-online-ours),
and the online section's paired differences (``report.online_section``: 95% t-intervals on
per-seed differences, docs/method.md#statistics)."""

from __future__ import annotations

from mlddpg.config.algorithms import PAIRED


def observation_types(m: dict, env: str) -> list[str]:
    """The observation types with offline or online runs of ``env``, o_unrelated first."""
    online = m.get("online", {}).get(env, {})
    return sorted(set(m.get(env, {})) | set(online), key=lambda o: o != "unrelated")


def offline_cells(m: dict, env: str, obs: str) -> list[tuple[int, str, dict]]:
    """(ERD size, algo, numbers) of the offline runs, by size, DDPG before ML-DDPG."""
    by_size = sorted(m.get(env, {}).get(obs, {}).items(), key=lambda kv: int(kv[0]))
    return [(int(size), algo, cell[algo]) for size, cell in by_size
            for algo in PAIRED if algo in cell]


def online_cells(m: dict, env: str, obs: str) -> list[tuple[str, str, dict]]:
    """(mode, algo, numbers) of the online section's runs ("online/ddpg" ...), as listed."""
    node = m.get("online", {}).get(env, {}).get(obs, {})
    return [(*name.split("/"), n) for name, n in node.items() if name != "paired"]


def comparisons(m: dict, env: str) -> list[tuple[str, tuple, tuple, dict]]:
    """(obs, (mode, algo) of the first, (mode, algo) of the second, the paired numbers) of
    each "first - second" comparison of the online section."""
    return [(obs, tuple(a.split("/")), tuple(b.split("/")), p)
            for obs, node in m.get("online", {}).get(env, {}).items()
            for a, b, p in ((*what.split(" - "), p) for what, p in node.get("paired", {}).items())]
