"""The fused engine computes the autograd engine's update (to float tolerance)."""

import copy
import dataclasses

import pytest
import torch

from mlddpg import ddpg, pretrain
from mlddpg.config import Params
from mlddpg.fused import FusedEngine
from mlddpg.replay import Transitions

P = Params()
NET = P.network


@pytest.fixture(scope="module")
def tr(arm_erd):
    return Transitions.from_erd(arm_erd, "unrelated")


def _pair(tr, seeds, layer, engine="fused"):
    cfg = dataclasses.replace(P.train, engine="autograd", tau=0.05)
    ref = ddpg.make_learner(18, 2, seeds, NET, cfg, layer)
    with torch.no_grad():  # start near the saturation bound so the penalty's gradient counts
        ref.actor.out.bias.add_(torch.tensor([4.9, -4.9]))
        ref.actor_target.load_state_dict(ref.actor.state_dict())
    fast = copy.deepcopy(ref)
    fcfg = dataclasses.replace(cfg, engine=engine)
    fast.engine = FusedEngine(fast, fcfg, compile=engine == "compiled")
    return ref, fast, cfg, fcfg


def _compare(ref, fast, rtol=2e-4, atol=2e-6):
    for name, m in ref.modules().items():
        other = fast.modules()[name].state_dict()
        for k, v in m.state_dict().items():
            torch.testing.assert_close(other[k], v, rtol=rtol, atol=atol, msg=f"{name}.{k}")


@pytest.mark.parametrize("algo", ["ddpg", "mlddpg"])
def test_fused_update_equals_autograd(tr, arm_erd, algo):
    seeds = (0, 5, 9)
    layer = pretrain.random_state_layer(arm_erd, "unrelated", seeds, NET) if algo == "mlddpg" else None
    ref, fast, cfg, fcfg = _pair(tr, seeds, layer)
    before = {k: v.clone() for k, v in fast.critic.state_dict().items()}
    for _ in range(8):
        cr, ar = ddpg.learning_step(ref, tr, cfg)
        cf, af = ddpg.learning_step(fast, tr, fcfg)
        torch.testing.assert_close(cf, cr, rtol=1e-4, atol=1e-5)
        torch.testing.assert_close(af, ar, rtol=1e-4, atol=1e-5)
    _compare(ref, fast)
    # the module itself moved (its parameters are views of the flat buffer)
    assert not torch.equal(fast.critic.state_dict()["hidden.weight"], before["hidden.weight"])
    if algo == "mlddpg":
        assert torch.equal(fast.critic.state.linear.weight, layer["linear.weight"])


def test_fused_state_round_trip(tr):
    _, fast, _, fcfg = _pair(tr, (1, 2), None)
    for _ in range(3):
        ddpg.learning_step(fast, tr, fcfg)
    saved = copy.deepcopy(fast.state())
    a = [ddpg.learning_step(fast, tr, fcfg)[0] for _ in range(3)]
    fast.load_state(saved)
    b = [ddpg.learning_step(fast, tr, fcfg)[0] for _ in range(3)]
    assert all(torch.equal(x, y) for x, y in zip(a, b))


def test_compiled_update_equals_autograd(tr):
    ref, fast, cfg, fcfg = _pair(tr, (0, 1), None, engine="compiled")
    for _ in range(4):
        ddpg.learning_step(ref, tr, cfg)
        ddpg.learning_step(fast, tr, fcfg)
    _compare(ref, fast)


def test_fused_engine_needs_batch_norm():
    from mlddpg.errors import ConfigError

    net = dataclasses.replace(NET, batch_norm=False)
    with pytest.raises(ConfigError, match="use engine autograd"):
        ddpg.make_learner(18, 2, (0,), net, dataclasses.replace(P.train, engine="fused"))
    ddpg.make_learner(18, 2, (0,), net, dataclasses.replace(P.train, engine="autograd"))
