"""The paper's protocol is written once (mlddpg/config/protocol.py): the -S flags `make paper`
passes are what DVC's own override parser reads back as that mapping, and the two copies a
reader sees (params.yaml's "[quick] paper: ..." comments, docs/getting-started.md) agree with it."""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from mlddpg.config.params import CollectConfig, PretrainConfig, TrainConfig
from mlddpg.config.protocol import PAPER, set_flags

ROOT = Path(__file__).resolve().parents[1]
hydra_parser = pytest.importorskip("hydra.core.override_parser.overrides_parser")


def _read_back(words: list[str]) -> dict[str, object]:
    """``-S key=value`` words parsed as `dvc exp run -S` parses them (Hydra's override grammar)."""
    texts = [w for flag, w in zip(words, words[1:]) if flag == "-S"]
    parsed = hydra_parser.OverridesParser.create().parse_overrides(texts)
    return {o.key_or_group: _plain(o.value()) for o in parsed}


def _plain(v):
    if isinstance(v, list):
        return [_plain(x) for x in v]
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    return v


def test_the_flags_read_back_as_the_protocol():
    assert _read_back(shlex.split(set_flags())) == PAPER
    out = subprocess.run([sys.executable, "-m", "mlddpg.config.protocol"], capture_output=True,
                         text=True, check=True, cwd=ROOT).stdout
    assert out.strip() == set_flags()


def test_the_protocol_takes_the_papers_values_from_the_config_defaults():
    """Sec. IV's numbers: 90K ERD, M = 5,000, 40,000 learning steps, tau = 1e-3 (and the
    dataclass defaults carry them: change one and the protocol follows)."""
    assert (PAPER["collect.size"], PAPER["pretrain.steps"], PAPER["train.steps"],
            PAPER["train.tau"]) == (90000, 5000, 40000, 0.001)
    assert (CollectConfig.size, PretrainConfig.steps, TrainConfig.steps, TrainConfig.tau) == (
        90000, 5000, 40000, 0.001)
    assert PAPER["grid.size"] == [15000, 30000, 90000] and PAPER["grid.seeds"] == "0-4"
    assert PAPER["octopus_grid.steps"] == 30000 and PAPER["octopus_grid.seeds"] == "0-2"


def _paper_comments() -> dict[str, str]:
    """params.yaml's ``key: quick  # [quick] paper: V`` (or "paper protocol: V") by dotted key;
    a bracketed V may continue on the comment lines below."""
    lines, found, section = (ROOT / "params.yaml").read_text().splitlines(), {}, None
    for i, line in enumerate(lines):
        if re.match(r"^[a-z_]+:", line):
            section = line.split(":")[0]
        m = re.match(r"^  ([a-z_]+):.*# \[quick\][^#]*?paper(?: protocol)?: (.*)$", line)
        if not m:
            continue
        text, j = m.group(2), i
        while text.startswith("[") and "]" not in text:
            j += 1
            text += " " + lines[j].split("#", 1)[1].strip()
        found[f"{section}.{m.group(1)}"] = text[:text.index("]") + 1] if text.startswith("[") \
            else text.split()[0].rstrip(",;")
    return found


def test_params_yaml_comments_give_the_protocols_values():
    comments = _paper_comments()
    assert len(comments) >= 13, sorted(comments)   # every [quick] value the paper overrides
    for key, text in comments.items():
        assert key in PAPER, f"params.yaml says {key} has a paper value; protocol.py has none"
        value = yaml.safe_load(text)
        assert value == PAPER[key] or str(value) == str(PAPER[key]), (key, text, PAPER[key])


def test_the_getting_started_copy_is_the_protocol():
    doc = (ROOT / "docs" / "getting-started.md").read_text()
    block = doc[doc.index("make paper   # ="):]
    block = block[:block.index("```")]
    words = shlex.split(" ".join(line.split("#", 1)[1].replace("\\", " ").replace("= dvc exp run", "")
                                 .split("(and the")[0] for line in block.splitlines() if "#" in line))
    quoted = _read_back(words)
    assert len(quoted) >= 10
    assert all(PAPER[k] == v for k, v in quoted.items()), quoted
