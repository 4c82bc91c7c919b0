"""The paper's protocol as params.yaml overrides: the one place it is written.

params.yaml holds the quick default of `make repro`; `make paper` runs the pipeline with the
overrides below (``python -m mlddpg.config.protocol`` prints them as `dvc exp run -S` flags,
which the Makefile's PAPER_SET is). A value that is a field of a config dataclass is that
field's default, which is the paper's (paper Sec. IV; [paper] in config/params.py), so the
protocol and the defaults cannot drift; the grids' values (prefix sizes, seeds, the octopus's
and the studies' lists) exist only here. tests/test_protocol.py checks the params.yaml comments
("[quick] paper: ...") and the copy in docs/getting-started.md against this mapping.
"""

from __future__ import annotations

from mlddpg.config.params import CollectConfig, PretrainConfig, TrainConfig

OBJECTIVES = ["reconstruction", "inverse", "reward", "next-observation", "self-predictive", "sale",
              "multistep"]

PAPER: dict[str, object] = {
    "grid.size": [15000, 30000, 90000],            # prefixes of one ERD (paper Sec. IV)
    "grid.seeds": "0-4",
    "collect.size": CollectConfig.size,
    "pretrain.steps": PretrainConfig.steps,        # M
    "train.steps": TrainConfig.steps,
    "train.tau": TrainConfig.tau,
    "train.eval_workers": 1,                       # the curve's rollouts on the second core
    "controls.size": [30000],
    "representation.objectives": OBJECTIVES,
    "representation.auxiliary": ["predictive", "self-predictive"],
    "representation.obs": ["unrelated", "redundant"],
    "octopus_grid.size": [90000],
    "octopus_grid.seeds": "0-2",
    "octopus_grid.steps": 30000,                   # the paper's octopus runs
    "octopus_grid.collect_size": 90000,
    "online_grid.obs": ["unrelated", "redundant"],
    "online_grid.runs": [{"name": "arm2", "env": "arm2", "seeds": "0-4", "steps": TrainConfig.steps}],
}


def flow(value: object) -> str:
    """A value in the flow syntax `dvc exp run -S` takes: ``[a,b]``, ``{k:v}``, scalars bare."""
    if isinstance(value, list):
        return "[" + ",".join(flow(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ",".join(f"{k}:{flow(v)}" for k, v in value.items()) + "}"
    return str(value)


def set_flags(overrides: dict[str, object] = PAPER) -> str:
    """The overrides as shell words: ``-S key=value``, quoted where the value has brackets."""
    words = []
    for key, value in overrides.items():
        text = f"{key}={flow(value)}"
        words.append(f"-S '{text}'" if any(c in text for c in "[]{}") else f"-S {text}")
    return " ".join(words)


if __name__ == "__main__":
    print(set_flags())
