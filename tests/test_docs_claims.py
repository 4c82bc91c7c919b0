"""What README.md and the user docs quote of the code's defaults: each number and default they
state is checked here against params.yaml or the engine's rule, so a change of either side
fails until the text follows (docs/results are dated records, not claims about today's
defaults, and are left out). The paths they quote: test_docs_paths.py."""

import re
from pathlib import Path

from mlddpg.common import threads
from mlddpg.config.params import load_params

ROOT = Path(__file__).parents[1]
README = (ROOT / "README.md").read_text()
START = (ROOT / "docs" / "getting-started.md").read_text()
RELIABILITY = (ROOT / "docs" / "reliability.md").read_text()
P = load_params(ROOT / "params.yaml")


def _one(pattern: str, text: str, where: str) -> re.Match:
    m = re.search(pattern, text, re.S)
    assert m is not None, f"{where} no longer states {pattern!r}: test the new wording"
    return m


def _k(n: int) -> str:
    return f"{n // 1000}K"


def _steps(n: int) -> str:
    return f"{n:,}"


def test_the_readme_commands_name_the_files_the_defaults_write():
    env, c, t = P.collect.env, P.collect, P.train_defaults
    erd = c.out.format(env=env, seed=c.seed)
    assert f"mlddpg collect --env {env} --out {erd}" in README
    assert t.data == erd  # what `train` and `pretrain` read by default is what collect wrote
    run = t.out.format(env=env, obs="unrelated", size=t.size, algo=t.algo, objective="", learner="",
                       mode="")
    assert f"mlddpg eval {run} " in README
    assert f"mlddpg view {run}/eval.rrd" in README
    assert "data/recordings/" in README and "data/recordings/" in (ROOT / "dvc.yaml").read_text()


def test_getting_started_states_the_train_defaults():
    t = P.train_defaults
    m = _one(r"`mlddpg train --obs unrelated` alone runs the params.yaml defaults \((\S+),\s+(\S+)\s+"
             r"prefix,\s+seeds\s+(\S+),\s+([\d,]+)\s+learning steps", START, "getting-started")
    assert m.groups() == ({"mlddpg": "ML-DDPG", "ddpg": "DDPG"}[t.algo], _k(t.size), t.seeds,
                          _steps(P.train.steps))
    assert "`data/runs/{env}-{obs}-{size}-{algo}`" in START and t.out.startswith(
        "data/runs/{env}-{obs}-{size}-{algo}")


def test_getting_started_states_the_quick_default():
    g, o, b = P.grid, P.octopus_grid, P.tasks[0]
    m = _one(r"ERD prefixes (\S+) and (\S+) of one (\S+) ERD, DDPG and ML-DDPG, seeds (\S+)\s+batched, "
             r"([\d,]+) learning steps with tau = ([\d.]+); the octopus on a (\S+) ERD, seeds (\S+), "
             r"([\d,]+)\s+steps; (\S+) \(params `tasks`\) on a (\S+) ERD, seeds (\S+), ([\d,]+) steps",
             START, "getting-started")
    assert m.groups() == (_k(g.size[0]), _k(g.size[1]), _k(P.collect.size), g.seeds,
                          _steps(P.train.steps), f"{P.train.tau:g}", _k(o.collect_size), o.seeds,
                          _steps(o.steps), b.env, _k(b.size), b.seeds, _steps(b.steps))


def test_the_zero_action_return_quoted_is_the_arms():
    from mlddpg.evaluate.rollout import zero_action_return

    m = _one(r"zero-action return is (-\d+)", START, "getting-started")
    assert int(m.group(1)) == round(zero_action_return("arm2", P))


def test_the_thread_rule_quoted_is_the_engines():
    words = {1: "one", 2: "two"}
    m = _one(r"`train.threads: 0` is the engine's rule: (\w+) thread", RELIABILITY, "reliability.md")
    assert m.group(1) == words[threads.RULE_THREADS]
    for doc in ("speed.md", "architecture.md"):
        m = _one(r"rule[^.]*? takes (\w+) thread|uses (\w+) thread", (ROOT / "docs" / doc).read_text(), doc)
        assert words[threads.RULE_THREADS] in (m.group(1), m.group(2)), doc
    m = _one(r"threads: 0 +# 0: the engine's rule, (\d) thread", (ROOT / "params.yaml").read_text(),
             "params.yaml")
    assert int(m.group(1)) == threads.RULE_THREADS
    assert P.train.threads == 0  # the rule is the default
