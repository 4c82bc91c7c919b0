"""The one learning step: eager and compiled engines equal a plain autograd reference, and
they run the named losses of ddpg.py (editing one changes what training learns)."""

import copy
import dataclasses

import pytest
import torch
from reference import actor_and_targets

from mlddpg.config.params import Params
from mlddpg.data.replay import Batch
from mlddpg.learn import ddpg, engine, pretrain
from mlddpg.learn.nets import frozen_stats
from mlddpg.learn.optim import Adam

P = Params()
NET = P.network
# the learner ablations' options (docs/results/fidelity.md): the same step differentiates them
ABLATED = dataclasses.replace(NET, bn_placement="every-layer", critic_action="input",
                              actor_output="tanh")
FIXED = dataclasses.replace(NET, bn_placement="fixed")


@pytest.fixture(scope="module")
def tr(terminal_tr):
    return terminal_tr


def _learner(seeds, layer, cfg, net=NET):
    lr = ddpg.make_learner(18, 2, seeds, net, cfg, layer)
    with torch.no_grad():  # start near the saturation bound so the penalty's gradient counts
        lr.actor.out.bias.add_(torch.tensor([5.0, -5.0]))
        lr.actor_target.load_state_dict(lr.actor.state_dict())
    return lr


def _reference_step(lr, opts, batch: Batch, cfg) -> tuple[torch.Tensor, torch.Tensor]:
    """Plain autograd and torch.optim.Adam through the module calls."""
    closs = ddpg.critic_loss(lr.critic, lr.critic_target, lr.actor_target, batch, cfg.gamma, cfg.critic_l2)
    opts[0].zero_grad()
    closs.sum().backward()
    opts[0].step()
    return closs.detach(), actor_and_targets(lr, opts[1], batch, cfg)


@pytest.mark.slow
@pytest.mark.parametrize("algo,compiled,net", [
    ("ddpg", False, NET), ("ddpg", True, NET), ("mlddpg", False, NET), ("mlddpg", True, NET),
    ("ddpg", True, ABLATED), ("mlddpg", True, FIXED)],
    ids=["ddpg-eager", "ddpg-compiled", "mlddpg-eager", "mlddpg-compiled",
         "ddpg-compiled-ablated", "mlddpg-compiled-fixed"])
def test_engine_equals_plain_autograd(tr, arm_erd, algo, compiled, net):
    seeds = (0, 5, 9)
    cfg = dataclasses.replace(P.train, tau=0.05)
    layer = pretrain.random_layer1_weights(arm_erd, "unrelated", seeds, net) if algo == "mlddpg" else None
    ref = _learner(seeds, layer, cfg, net)
    fast = copy.deepcopy(ref)
    opts = [torch.optim.Adam([p for p in m.parameters() if p.requires_grad], lr=lr_)
            for m, lr_ in ((ref.critic, cfg.critic_lr), (ref.actor, cfg.actor_lr))]
    step = engine.step_function(engine.Engine(compiled=compiled, threads=1))
    gens = [torch.Generator().manual_seed(s) for s in seeds]
    saw_terminal = saw_saturation = False
    for _ in range(5):
        batch = tr.batch(tr.indices(gens, 64))
        saw_terminal |= bool(batch.terminal.any())
        with torch.no_grad(), frozen_stats(ref.actor):
            saw_saturation |= bool((ref.actor(batch.obs).abs() > cfg.saturation_bound).any())
        cr, ar = _reference_step(ref, opts, batch, cfg)
        cf, af = step(fast, batch, cfg)
        torch.testing.assert_close(cf, cr, rtol=1e-5, atol=1e-6)
        torch.testing.assert_close(af, ar, rtol=1e-5, atol=1e-6)
    assert saw_terminal and (saw_saturation or net.actor_output == "tanh")  # tanh: never beyond
    # Batch norm on the hidden layers (every-layer) divides ReLU units of near-zero variance by
    # sqrt(var + 1e-5): the compiled kernels' reordered sums grow there to ~3e-5 in a weight after
    # 5 Adam steps (the losses above still agree to 1e-5; eager agrees to 1e-8 everywhere)
    atol = 1e-4 if compiled and net.bn_placement == "every-layer" else 1e-6
    for name, m in ref.modules().items():
        mine = fast.modules()[name].state_dict()
        for k, v in m.state_dict().items():
            torch.testing.assert_close(mine[k], v, rtol=1e-5, atol=atol, msg=f"{name}.{k}")
    if algo == "mlddpg":
        assert torch.equal(fast.critic.state.linear.weight, layer["linear.weight"])


def test_adam_equals_torch_adam():
    gen = torch.Generator().manual_seed(0)
    w = [torch.randn(3, 4, generator=gen), torch.randn(5, generator=gen)]
    ref = [x.clone().requires_grad_(True) for x in w]
    opt, mine = torch.optim.Adam(ref, lr=1e-2), Adam([x.clone() for x in w], lr=1e-2)
    for _ in range(20):
        grads = [torch.randn(x.shape, generator=gen) for x in w]
        for p, g in zip(ref, grads):
            p.grad = g.clone()
        opt.step()
        mine.step(grads)
    for a, b in zip(mine.params, ref):
        torch.testing.assert_close(a, b.detach(), rtol=1e-6, atol=1e-7)


def _run_steps(tr, cfg, compiled: bool, n: int = 3):
    lr = ddpg.make_learner(18, 2, (0,), NET, cfg)
    step = engine.step_function(engine.Engine(compiled=compiled, threads=1))
    for _ in range(n):
        step(lr, tr.batch(tr.indices(lr.gens, 64)), cfg)
    return lr.critic.hidden.weight.detach().clone()


@pytest.mark.slow
@pytest.mark.parametrize("compiled", [False, True])
def test_editing_the_named_critic_loss_changes_training(tr, monkeypatch, compiled):
    cfg = P.train
    before = _run_steps(tr, cfg, compiled)
    assert torch.equal(_run_steps(tr, cfg, compiled), before)  # deterministic
    original = ddpg.critic_loss
    monkeypatch.setattr(ddpg, "critic_loss", lambda *a, **k: 3 * original(*a, **k))
    assert not torch.equal(_run_steps(tr, cfg, compiled), before)


def test_learner_state_round_trip(tr):
    cfg = P.train
    a = ddpg.make_learner(18, 2, (0, 1), NET, cfg)
    step = engine.step_function(engine.Engine(compiled=False, threads=1))
    for _ in range(3):
        step(a, tr.batch(tr.indices(a.gens, 64)), cfg)
    b = ddpg.make_learner(18, 2, (0, 1), NET, cfg)
    b.load_state(copy.deepcopy(a.state()))
    batch_a, batch_b = tr.batch(tr.indices(a.gens, 64)), tr.batch(tr.indices(b.gens, 64))
    assert torch.equal(batch_a.obs, batch_b.obs)
    ca, _ = step(a, batch_a, cfg)
    cb, _ = step(b, batch_b, cfg)
    assert torch.equal(ca, cb)
    assert torch.equal(a.actor.hidden.weight, b.actor.hidden.weight)


def test_engine_rule_reads_only_the_configuration():
    t = P.train
    assert engine.choose(dataclasses.replace(t, steps=40000), 5) == engine.Engine(True, 1)
    assert engine.choose(dataclasses.replace(t, steps=40000, threads=2), 10) == engine.Engine(True, 2)
    assert engine.choose(dataclasses.replace(t, steps=3000), 3) == engine.Engine(False, 1)
    assert engine.choose(dataclasses.replace(t, steps=3000, engine="compiled", threads=1), 10) == \
        engine.Engine(True, 1)
    assert engine.choose(dataclasses.replace(t, steps=40000, engine="eager"), 1) == engine.Engine(False, 1)
    assert engine.choose(dataclasses.replace(t, steps=40000, eval_workers=1), 5) == engine.Engine(True, 1)
