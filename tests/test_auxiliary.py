"""Layer-1 mode auxiliary: one shared layer 1 that learns from the critic's loss plus the
objective's, in the one learning step; both engines equal a plain autograd reference, the actor's
loss never reaches the layer, and a checkpoint carries the head, its Adam and the EMA copy."""

import copy
import dataclasses
import json

import pytest
import torch
from reference import actor_and_targets
from typer.testing import CliRunner

from mlddpg.cli import app
from mlddpg.config.algorithms import label, run_algo
from mlddpg.config.params import Params
from mlddpg.learn import auxiliary, ddpg, engine, learners, pretrain, td3

P = Params()
NET = P.network
CFG = dataclasses.replace(P.train, tau=0.05, layer1_mode="auxiliary", aux_weight=0.5)


@pytest.fixture(scope="module")
def tr(terminal_tr):
    return terminal_tr


def _aux_learner(seeds, name, pretrained, make=ddpg.make_learner, cfg=CFG):
    lr = make(18, 2, seeds, NET, cfg, None)
    model = auxiliary.model_network(name, len(seeds), 18, 2, NET, seeds, None)
    pcfg = dataclasses.replace(P.pretrain, objective=name, ema=0.1)
    return auxiliary.attach(lr, model, pretrain.objective(name), cfg, pcfg, pretrained)


def _reference_step(lr, opts, batch, cfg):
    """Plain autograd and torch.optim.Adam: L_critic + w L_objective for the critic (its layer 1
    included) and the head, then the actor, then the EMA copy and the soft updates."""
    aux = lr.aux
    closs = ddpg.critic_loss(lr.critic, lr.critic_target, lr.actor_target, batch, cfg.gamma, cfg.critic_l2)
    oloss = auxiliary.auxiliary_loss(aux, batch)
    for o in opts:
        o.zero_grad()
    (closs.sum() + cfg.aux_weight * oloss.sum()).backward()
    opts[0].step()
    opts[2].step()
    if hasattr(aux.model, "target"):
        with torch.no_grad():
            for t, s in zip(aux.model.target.parameters(), aux.model.state.parameters()):
                t.copy_(t + aux.cfg.ema * (s - t))
            for t, s in zip(aux.model.target.buffers(), aux.model.state.buffers()):
                t.copy_(s)
    return closs.detach(), actor_and_targets(lr, opts[1], batch, cfg)


@pytest.mark.slow
@pytest.mark.parametrize("name,pretrained,compiled", [
    ("predictive", False, False), ("self-predictive", True, False), ("self-predictive", True, True),
    ("reconstruction", False, True), ("sale", False, True)])
def test_auxiliary_step_equals_plain_autograd(tr, name, pretrained, compiled):
    seeds = (0, 3)
    ref = _aux_learner(seeds, name, pretrained)
    fast = copy.deepcopy(ref)
    layer = ref.critic.state
    opts = [torch.optim.Adam(ref.critic_opt.params, lr=CFG.critic_lr),
            torch.optim.Adam(ref.actor_opt.params, lr=CFG.actor_lr),
            torch.optim.Adam(ref.aux.opt.params, lr=ref.aux.cfg.lr)]
    assert {id(p) for p in layer.parameters()} <= {id(p) for p in ref.critic_opt.params}
    assert not {id(p) for p in layer.parameters()} & {id(p) for p in ref.actor_opt.params}
    step = engine.step_function(engine.Engine(compiled=compiled, threads=1))
    gens = [torch.Generator().manual_seed(s) for s in seeds]
    start = layer.linear.weight.detach().clone()
    for _ in range(5):
        batch = tr.batch(tr.indices(gens, 64))
        cr, ar = _reference_step(ref, opts, batch, CFG)
        cf, af = step(fast, batch, CFG)
        torch.testing.assert_close(cf, cr, rtol=1e-5, atol=1e-6)
        torch.testing.assert_close(af, ar, rtol=1e-5, atol=1e-6)
    for net_name, m in ref.modules().items():
        mine = fast.modules()[net_name].state_dict()
        for k, v in m.state_dict().items():
            torch.testing.assert_close(mine[k], v, rtol=1e-5, atol=1e-6, msg=f"{net_name}.{k}")
    for k, v in ref.aux.model.state_dict().items():
        torch.testing.assert_close(fast.aux.model.state_dict()[k], v, rtol=1e-5, atol=1e-6, msg=k)
    assert not torch.equal(fast.critic.state.linear.weight, start)  # layer 1 keeps learning
    assert fast.actor.state is fast.critic.state is fast.aux.model.state


def test_the_actor_loss_never_reaches_the_shared_layer_and_the_ema_copy_gets_no_gradient(tr):
    lr = _aux_learner((0, 1), "self-predictive", True)
    batch = tr.batch(tr.indices(lr.gens, 64))
    layer = list(lr.critic.state.parameters())
    aloss = ddpg.actor_loss(lr.actor, lr.critic, batch.obs, 50.0, 5.0)
    through_actor = torch.autograd.grad(lr.actor(batch.obs).sum(), layer, allow_unused=True)
    assert all(g is None for g in through_actor)
    assert all(g is not None for g in torch.autograd.grad(aloss.sum(), lr.actor_opt.params))
    oloss = auxiliary.auxiliary_loss(lr.aux, batch)
    assert all(g is not None for g in torch.autograd.grad(oloss.sum(), layer, allow_unused=True))
    assert not any(p.requires_grad for p in lr.aux.model.target.parameters())  # outside the graph
    assert not {id(p) for p in lr.aux.model.target.parameters()} & \
        {id(p) for p in lr.aux.opt.params + lr.critic_opt.params}
    # the objective's weight reaches layer 1: 0 and 0.5 move it differently on the same batch
    zero = dataclasses.replace(CFG, aux_weight=0.0)
    a, b = _aux_learner((0,), "predictive", False, cfg=zero), _aux_learner((0,), "predictive", False)
    step = engine.step_function(engine.Engine(compiled=False, threads=1))
    batch = tr.batch(tr.indices(a.gens, 64))
    step(a, batch, zero)
    step(b, batch, CFG)
    assert not torch.equal(a.critic.state.linear.weight, b.critic.state.linear.weight)


def test_an_auxiliary_learner_resumes_exactly_and_td3_shares_the_layer_with_both_critics(tr):
    a = _aux_learner((0, 1), "self-predictive", False, make=td3.make_twin_learner)
    assert a.critic.state is a.critic2.state is a.actor.state
    assert a.critic2_target.state is not a.critic.state
    step = learners.TD3.stepper(engine.Engine(compiled=False, threads=1), {})
    for n in range(1, 4):
        step(a, tr.batch(tr.indices(a.gens, 64)), CFG, n)
    b = _aux_learner((0, 1), "self-predictive", False, make=td3.make_twin_learner)
    b.load_state(copy.deepcopy(a.state()))
    assert b.critic.state is b.critic2.state is b.aux.model.state
    for n in range(4, 6):
        ca, _ = step(a, tr.batch(tr.indices(a.gens, 64)), CFG, n)
        cb, _ = step(b, tr.batch(tr.indices(b.gens, 64)), CFG, n)
        assert torch.equal(ca, cb)
    for k, v in a.aux.model.state_dict().items():
        assert torch.equal(b.aux.model.state_dict()[k], v), k
    assert torch.equal(a.aux.opt.m[0], b.aux.opt.m[0])


def test_train_layer1_mode_auxiliary_names_and_records_the_run(tmp_path, arm_erd_file, params_file,
                                                               monkeypatch):
    monkeypatch.chdir(tmp_path)
    base = ["--data", str(arm_erd_file), "--size", "2000", "--seeds", "0", "--params", str(params_file)]
    r = CliRunner().invoke(app, ["pretrain", "--objective", "self-predictive", "--steps", "20",
                                 "--out", "m.pt", *base])
    assert r.exit_code == 0, r.output
    r = CliRunner().invoke(app, ["train", "--algo", "mlddpg", "--layer1-mode", "auxiliary",
                                 "--model", "m.pt", "--steps", "20", "--eval-interval", "10", *base])
    assert r.exit_code == 0, r.output
    run = tmp_path / "data" / "runs" / "arm2-unrelated-2000-mlddpg-self-predictive-aux"
    info = json.loads((run / "run.json").read_text())
    assert info["train"]["layer1_mode"] == "auxiliary" and info["objective"] == "self-predictive"
    frozen = pretrain.layer1_weights(pretrain.load("m.pt"), (0,), NET)
    ck = torch.load(run / "checkpoint.pt", weights_only=True)["learner"]
    assert not torch.equal(ck["actor"]["state.linear.weight"], frozen["linear.weight"])  # it learned
    assert set(ck["aux"]) == {"model", "opt"} and "target.linear.weight" in ck["aux"]["model"]
    for args, msg in ((["--algo", "mlddpg-random", "--layer1-mode", "auxiliary"], "not mlddpg-random"),
                      (["--layer1-mode", "loose"], "--layer1-mode must be one of frozen, auxiliary"),
                      (["--algo", "ddpg", "--layer1-mode", "auxiliary", "--objective", "multistep"],
                       "one-step objective")):
        bad = CliRunner().invoke(app, ["train", *args, *base])
        assert bad.exit_code == 2 and msg in bad.output, bad.output
        assert len(bad.output.strip().splitlines()) == 1
    assert run_algo("ddpg", None, None, "auxiliary") == "ddpg:predictive/aux"
    assert label("mlddpg:self-predictive/aux+td3bc") == "ML-DDPG (self-predictive, auxiliary), TD3+BC"
    assert run_algo("mlddpg", "predictive", None, "frozen") == "mlddpg"
