"""The learners of ``config.learners.LEARNERS``: how each builds its networks and runs one
learning step, behind one small protocol the trainer calls (``make``, ``stepper``).

A stepper is ``(learner, batch, cfg, n) -> (critic loss, actor loss)`` for the n-th learning
step (1-based): DDPG's ignores n; TD3's draws the target-policy noise from each seed's
"target-noise" stream and updates the actor on every ``policy_delay``-th step. Each wraps its
module's one ``learning_step`` with the run's engine (``learn.engine.wrap``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import partial

from mlddpg.common.schema import build
from mlddpg.config.learners import TD3BCConfig, TD3Config
from mlddpg.learn import ddpg, td3
from mlddpg.learn.engine import Engine, wrap
from mlddpg.learn.member_values import MemberValues, uniform


@dataclass(frozen=True)
class LearnerKind:
    make: Callable       # (obs_dim, act_dim, seeds, net, cfg, layer1, obs) -> ddpg.Learner
    stepper: Callable    # (engine, settings: the run's learner sections) -> step


def _ddpg_stepper(engine: Engine, settings: dict) -> Callable:
    fn = wrap(engine, ddpg, "learning_step")
    return lambda learner, batch, cfg, n: fn(learner, batch, cfg)


def _td3_stepper(engine: Engine, settings: dict, bc: bool = False) -> Callable:
    """TD3's step, TD3+BC's with ``bc`` (``settings``: the run's recorded sections; a missing
    one takes the defaults, as params do; each member's values are ``learner.values``, the
    policy delay, which shapes the graph, is the run's)."""
    delay = build(TD3Config, settings.get("td3", {}), "td3").policy_delay
    fn = wrap(engine, td3, "learning_step")

    def step(learner, batch, cfg, n: int):
        noise = td3.target_noise(learner, tuple(batch.action.shape[1:]), learner.values.target_noise)
        return fn(learner, batch, noise, cfg, n % delay == 0, bc)

    return step


def run_values(seeds, cfg, settings: dict) -> MemberValues:
    """Every seed of a run with the run's values: its train settings and its recorded td3 and
    td3bc sections (a missing one: the defaults)."""
    return uniform(len(seeds), cfg, build(TD3Config, settings.get("td3", {}), "td3"),
                   build(TD3BCConfig, settings.get("td3bc", {}), "td3bc"))


DDPG = LearnerKind(ddpg.make_learner, _ddpg_stepper)
TD3 = LearnerKind(td3.make_twin_learner, _td3_stepper)
TD3BC = LearnerKind(td3.make_twin_learner, partial(_td3_stepper, bc=True))
