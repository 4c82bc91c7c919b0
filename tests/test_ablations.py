"""The learner ablations' network options (``network.bn_placement``, ``critic_action``,
``actor_output``; docs/results/fidelity.md): each does what it says, and a run with them
writes a policy that reads back to the same actions."""

import dataclasses

import pytest
import torch

from mlddpg.common.errors import ConfigError
from mlddpg.common.schema import to_dict
from mlddpg.config.params import NetworkConfig, Params
from mlddpg.data.replay import Transitions
from mlddpg.evaluate.during_training import CurveEvaluator
from mlddpg.learn import ddpg, pretrain, trainer
from mlddpg.learn.nets import BatchNorm
from mlddpg.learn.policy_file import load_policy
from mlddpg.runs.spec import RunSpec

P = Params()
CFG = dataclasses.replace(P.train, tau=0.05)
EVERY = dataclasses.replace(P.network, bn_placement="every-layer", critic_action="input",
                            actor_output="tanh")
FIXED = dataclasses.replace(P.network, bn_placement="fixed")


@pytest.fixture(scope="module")
def tr(arm_erd):
    return Transitions.from_erd(arm_erd, "unrelated")


def _steps(lr, tr, n=10):
    for _ in range(n):
        ddpg.learning_step(lr, tr.batch(tr.indices(lr.gens, 64)), CFG)


def _copy(module):
    return {k: v.clone() for k, v in module.state_dict().items()}


def test_fixed_standardisation_is_the_erds_and_never_moves(tr):
    lr = ddpg.make_learner(18, 2, (0, 1), FIXED, CFG, obs=tr.obs)
    norm = lr.critic.state.norm
    torch.testing.assert_close(norm.running_mean[1, 0], tr.obs.mean(0))
    torch.testing.assert_close(norm.running_var[0, 0], tr.obs.var(0))
    before = {name: _copy(m.state.norm) for name, m in lr.modules().items()}
    w = lr.critic.state.linear.weight.clone()
    _steps(lr, tr)
    for name, m in lr.modules().items():
        for k, v in m.state.norm.state_dict().items():
            assert torch.equal(v, before[name][k]), (name, k)
    assert not torch.equal(w, lr.critic.state.linear.weight)  # the layer's weights still learn
    opt = {id(p) for p in lr.critic_opt.params}
    assert id(norm.weight) not in opt and id(norm.bias) not in opt
    with pytest.raises(ValueError, match="need the observations"):
        ddpg.make_learner(18, 2, (0,), FIXED, CFG)


def test_tanh_actor_stays_within_the_penalty_bound(tr):
    lr = ddpg.make_learner(18, 2, (0,), EVERY, CFG)
    with torch.no_grad():
        lr.actor.out.bias.add_(torch.tensor([40.0, -40.0]))
    pi = lr.actor(tr.obs[:64].unsqueeze(0))
    assert pi.abs().max() <= CFG.saturation_bound
    torch.testing.assert_close(pi[0, :, 0], torch.full((64,), CFG.saturation_bound))
    lin = ddpg.make_learner(18, 2, (0,), P.network, CFG)
    with torch.no_grad():
        lin.actor.out.bias.add_(torch.tensor([40.0, -40.0]))
    assert lin.actor(tr.obs[:64].unsqueeze(0)).abs().max() > 30  # the linear output is unbounded


def test_action_at_the_critic_input_learns_under_a_frozen_layer_1(tr, arm_erd):
    layer = pretrain.random_layer1_weights(arm_erd, "unrelated", (0, 1), EVERY)
    lr = ddpg.make_learner(18, 2, (0, 1), EVERY, CFG, layer)
    c = lr.critic
    assert c.hidden.weight.shape == (2, 100, 100)  # no action at layer 2
    frozen, w_a = _copy(c.state), c.action_in.clone()
    o, a = tr.obs[:32].expand(2, -1, -1), tr.action[:32].expand(2, -1, -1)
    assert not torch.allclose(c(o, a), c(o, -a))  # Q depends on the action through layer 1
    _steps(lr, tr)
    assert all(torch.equal(v, c.state.state_dict()[k]) for k, v in frozen.items())
    assert not torch.equal(w_a, c.action_in)
    assert any(w is c.action_in for w in c.weights())  # W_a carries the critic's L2


def test_every_layer_batch_norm_moves_its_statistics(tr, arm_erd):
    layer = pretrain.random_layer1_weights(arm_erd, "unrelated", (0,), EVERY)
    lr = ddpg.make_learner(18, 2, (0,), EVERY, CFG, layer)
    norms = [m for m in (*lr.actor.norms, lr.critic.norm)]
    assert all(isinstance(m, BatchNorm) for m in norms) and len(norms) == 3
    before = [m.running_mean.clone() for m in norms]
    _steps(lr, tr, 3)
    assert all(not torch.equal(b, m.running_mean) for b, m in zip(before, norms))
    default = ddpg.make_learner(18, 2, (0,), P.network, CFG)
    assert default.actor.norms is None and default.critic.norm is None


def test_unknown_or_contradictory_options_are_config_errors():
    with pytest.raises(ConfigError, match="bn_placement must be"):
        NetworkConfig(bn_placement="everywhere")
    with pytest.raises(ConfigError, match="actor_output must be"):
        NetworkConfig(actor_output="sigmoid")
    with pytest.raises(ConfigError, match="needs network.batch_norm"):
        NetworkConfig(batch_norm=False, bn_placement="fixed")


def test_a_run_with_the_options_writes_a_policy_that_reads_back(tr, tmp_path):
    cfg = dataclasses.replace(P.train, steps=30, eval_interval=10, checkpoint_interval=20)
    run = trainer.Run(RunSpec("arm2", "ddpg", "unrelated", (0, 1), "erd.npz", 3000), cfg, EVERY,
                      to_dict(P.arm2))
    ev = CurveEvaluator("arm2", P, "unrelated", (0, 1), tr.action_mean, tr.action_std,
                        cfg.gamma, cfg.saturation_bound)
    trainer.train(run, tr, ev, tmp_path)
    pol = load_policy(tmp_path)
    assert pol.actor.output == "tanh" and len(pol.actor.norms) == 2
    assert pol.critic.action_in is not None and pol.critic.norm is not None
    o = tr.obs[:16].expand(2, -1, -1)
    torch.testing.assert_close(pol.actor.greedy()(o), pol.actor(o), rtol=0, atol=0)
    # the written weights are the learned ones, not a fresh draw
    fresh = ddpg.make_learner(18, 2, (0, 1), EVERY, cfg).actor.eval()
    assert not torch.allclose(fresh(o), pol.actor(o))


def test_greedy_of_an_ablated_actor_is_the_evaluation_policy_in_any_mode(tr):
    """Online collection asks a training-mode actor for greedy(): it must act on the running
    statistics and leave them alone, as the default fast path does."""
    lr = ddpg.make_learner(18, 2, (0,), EVERY, CFG)
    _steps(lr, tr, 3)
    assert lr.actor.training
    stats = _copy(lr.actor)
    o = tr.obs[:1].unsqueeze(0)
    a = lr.actor.greedy()(o)
    assert lr.actor.training and all(torch.equal(v, lr.actor.state_dict()[k]) for k, v in stats.items())
    assert not torch.allclose(lr.actor.greedy()(10 * o), a)  # not the constant of batch statistics
    lr.actor.eval()
    torch.testing.assert_close(lr.actor(o), a, rtol=0, atol=0)


# --- why batch norm costs DDPG: one change each (network.bn_affine, bn_actor_loss, bn_target) ---
def test_bn_affine_false_keeps_scale_one_and_shift_zero(tr):
    net = dataclasses.replace(P.network, bn_affine=False)
    lr = ddpg.make_learner(18, 2, (0, 1), net, CFG)
    _steps(lr, tr)
    for m in (lr.actor, lr.critic):
        norm = m.state.norm
        assert torch.equal(norm.weight, torch.ones_like(norm.weight))
        assert torch.equal(norm.bias, torch.zeros_like(norm.bias))
        assert not torch.equal(norm.running_mean, torch.zeros_like(norm.running_mean))  # still moves
    opt = {id(p) for p in lr.critic_opt.params + lr.actor_opt.params}
    assert id(lr.critic.state.norm.weight) not in opt
    on = ddpg.make_learner(18, 2, (0, 1), P.network, CFG)  # the default learns them
    _steps(on, tr)
    assert not torch.equal(on.critic.state.norm.weight, torch.ones_like(on.critic.state.norm.weight))


def _moved_stats(lr, tr):
    """Some steps, so that running and batch statistics differ."""
    _steps(lr, tr, 20)
    return tr.batch(tr.indices(lr.gens, 64))


def test_bn_actor_loss_running_is_the_eval_mode_critic_in_the_actor_loss(tr):
    net = dataclasses.replace(P.network, bn_actor_loss="running")
    lr = ddpg.make_learner(18, 2, (0, 1), net, CFG)
    b = _moved_stats(lr, tr)
    stats = _copy(lr.critic.state.norm)
    got = ddpg.actor_loss(lr.actor, lr.critic, b.obs, 1.0, 5.0)
    lr.critic.eval()
    pi = lr.actor(b.obs)
    want = (-lr.critic(b.obs, pi) + ddpg.saturation_penalty(pi, 5.0)).mean(-1)
    lr.critic.train()
    torch.testing.assert_close(got, want, rtol=0, atol=0)
    assert all(torch.equal(v, stats[k]) for k, v in lr.critic.state.norm.state_dict().items())
    default = ddpg.make_learner(18, 2, (0, 1), P.network, CFG)
    b = _moved_stats(default, tr)
    assert not torch.equal(ddpg.actor_loss(default.actor, default.critic, b.obs, 1.0, 5.0),
                           _eval_actor_loss(default, b.obs))


def _eval_actor_loss(lr, o):
    lr.critic.eval()
    try:
        pi = lr.actor(o)
        return (-lr.critic(o, pi) + ddpg.saturation_penalty(pi, 5.0)).mean(-1)
    finally:
        lr.critic.train()


def test_bn_target_batch_normalises_the_targets_with_each_batch(tr):
    net = dataclasses.replace(P.network, bn_target="batch")
    lr = ddpg.make_learner(18, 2, (0, 1), net, CFG)
    b = _moved_stats(lr, tr)
    t = lr.critic_target.state.norm
    before = _copy(t)
    x = b.next_obs
    mean, var = x.mean(1, keepdim=True), (x - x.mean(1, keepdim=True)).square().mean(1, keepdim=True)
    want = lr.critic_target.state.linear((x - mean) * torch.rsqrt(var + t.eps) * t.weight + t.bias).relu()
    with torch.no_grad():
        torch.testing.assert_close(lr.critic_target.state(x), want)
    assert all(torch.equal(v, before[k]) for k, v in t.state_dict().items())  # no stat moved
    assert lr.critic_target.training and lr.actor_target.training  # batch statistics
    default = ddpg.make_learner(18, 2, (0, 1), P.network, CFG)
    assert not default.critic_target.training and not default.actor_target.training


def test_the_batch_norm_changes_need_a_batch_norm():
    with pytest.raises(ConfigError, match="bn_target needs network.batch_norm"):
        NetworkConfig(bn_placement="fixed", bn_target="batch")
    with pytest.raises(ConfigError, match="bn_affine needs"):
        NetworkConfig(batch_norm=False, bn_affine=False)
