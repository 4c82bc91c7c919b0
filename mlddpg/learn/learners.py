"""The learners of ``config.algorithms.LEARNERS``: how each builds its networks and runs one
learning step, behind one small protocol the trainer calls (``make``, ``stepper``).

A stepper is ``(learner, batch, cfg, n) -> (critic loss, actor loss)`` for the n-th learning
step (1-based): DDPG's ignores n; TD3's draws the target-policy noise from each seed's
"target-noise" stream and updates the actor on every ``policy_delay``-th step. Each wraps its
module's one ``learning_step`` with the run's engine (``learn.engine.wrap``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from mlddpg.common.schema import build
from mlddpg.config.learners import TD3BCConfig, TD3Config
from mlddpg.learn import ddpg, td3
from mlddpg.learn.engine import Engine, wrap


@dataclass(frozen=True)
class LearnerKind:
    make: Callable       # (obs_dim, act_dim, seeds, net, cfg, state_layer, obs) -> ddpg.Learner
    stepper: Callable    # (engine, settings: the run's learner sections) -> step


def _ddpg_stepper(engine: Engine, settings: dict) -> Callable:
    fn = wrap(engine, ddpg, "learning_step")
    return lambda lr, batch, cfg, n: fn(lr, batch, cfg)


def _td3_stepper(engine: Engine, settings: dict) -> Callable:
    cfg3 = build(TD3Config, settings.get("td3", {}), "td3")
    alpha = build(TD3BCConfig, settings["td3bc"], "td3bc").alpha if "td3bc" in settings else None
    fn = wrap(engine, td3, "learning_step")

    def step(lr, batch, cfg, n: int):
        noise = td3.target_noise(lr, tuple(batch.action.shape[1:]), cfg3.target_noise)
        return fn(lr, batch, noise, cfg, cfg3, n % cfg3.policy_delay == 0, alpha)

    return step


DDPG = LearnerKind(ddpg.make_learner, _ddpg_stepper)
TD3 = LearnerKind(td3.make_twin_learner, _td3_stepper)
TD3BC = LearnerKind(td3.make_twin_learner, _td3_stepper)  # its settings hold td3bc
