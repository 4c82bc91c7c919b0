"""Representation objectives: each is one loss on the same layer 1, which then drops into the
same ML-DDPG loop; the probes and the pictures of the learned state."""

import copy
import dataclasses

import numpy as np
import pytest
import torch

from mlddpg.common.errors import ConfigError
from mlddpg.common.schema import to_dict
from mlddpg.config.algorithms import OBJECTIVE_NAMES, label, objective_suffix
from mlddpg.config.params import Params
from mlddpg.data.replay import Transitions
from mlddpg.evaluate import probe
from mlddpg.learn import ddpg, engine, pretrain

P = Params()


def test_every_objective_name_has_a_loss():
    from mlddpg.learn.objectives import Objective

    assert OBJECTIVE_NAMES[0] == "predictive"  # the paper's L_m: paths and labels omit it
    assert all(isinstance(pretrain.objective(n), Objective) for n in OBJECTIVE_NAMES)
    assert pretrain.objective("predictive").head is None
    with pytest.raises(ConfigError, match="unknown objective 'nope'"):
        pretrain.objective("nope")
    assert objective_suffix("predictive") == "" and objective_suffix("inverse") == "-inverse"
    assert label("mlddpg:next-observation") == "ML-DDPG (next-observation)"


@pytest.mark.parametrize("name", OBJECTIVE_NAMES)
def test_each_objective_falls_and_its_layer_drops_into_mlddpg(arm_erd, name):
    cfg = dataclasses.replace(P.pretrain, steps=300, log_interval=50, objective=name)
    res = pretrain.fit(arm_erd.prefix(2000), "unrelated", (0, 1), cfg, P.network)
    for seed in (0, 1):
        c = res.curve[res.curve[:, 1] == seed, 2]
        assert c[-1] < 0.7 * c[0], (name, c)
    held = pretrain.held_out_loss(res.model, arm_erd, "unrelated", 2000, cfg)
    assert held["held_out"] and held["samples"] == 1000 and len(held["loss"]) == 2
    blob = {"state_dict": res.model.state_dict(), "seeds": [0, 1], "network": to_dict(P.network)}
    layer = pretrain.layer1_weights(blob, (0, 1), P.network)
    lr = ddpg.make_learner(18, 2, (0, 1), P.network, P.train, layer)
    tr = Transitions.from_erd(arm_erd, "unrelated")
    step = engine.step_function(engine.Engine(False, 1))
    for _ in range(5):
        step(lr, tr.batch(tr.indices(lr.gens, 64)), P.train)
    assert torch.equal(lr.actor.state.linear.weight, layer["linear.weight"])


def test_reconstruction_target_is_the_observation_itself():
    from mlddpg.data.replay import Batch
    from mlddpg.learn.objectives import build_head_model

    gens = [torch.Generator().manual_seed(0)]
    m = build_head_model(pretrain.objective("reconstruction"), 1, 3, 1, P.network, gens)
    o = torch.randn(1, 8, 3)
    b = Batch(o, torch.zeros(1, 8, 1), torch.zeros(1, 8), o, torch.zeros(1, 8))
    loss, term, zero = pretrain.objective("reconstruction").loss(m, b, P.pretrain)
    want = (o - m.head(m.state(o))).square().sum(-1).mean(-1)
    torch.testing.assert_close(loss, want)
    assert float(zero) == 0.0


def test_correlation_and_pca_on_known_answers():
    rng = np.random.default_rng(0)
    state = rng.standard_normal((200, 3))
    feats = np.column_stack((state[:, 0], -2 * state[:, 1], np.ones(200), rng.standard_normal(200)))
    corr = probe.unit_state_correlation(feats, state)
    np.testing.assert_allclose(corr[0, 0], 1.0)
    np.testing.assert_allclose(corr[1, 1], -1.0)
    assert corr[2].tolist() == [0.0, 0.0, 0.0] and abs(corr[3]).max() < 0.25
    line = np.outer(np.linspace(-1, 1, 50), [3.0, 4.0, 0.0])
    xy = probe.pca_2d(line)
    np.testing.assert_allclose(np.abs(xy[:, 0]), 5 * np.abs(np.linspace(-1, 1, 50)), atol=1e-9)
    np.testing.assert_allclose(xy[:, 1], 0.0, atol=1e-9)


def test_few_sample_probe_prefers_a_compact_representation():
    rng = np.random.default_rng(1)
    state = rng.standard_normal((2000, 4))
    compact = state @ rng.standard_normal((4, 6))
    noisy = np.hstack((state, rng.standard_normal((2000, 16))))  # a random layer mixes noise in
    wide = np.maximum(0, noisy @ rng.standard_normal((20, 100)))
    assert probe.few_sample_r2(compact, state).mean() > 0.99
    assert probe.few_sample_r2(wide, state).mean() < 0.9


def test_self_predictive_target_is_an_ema_copy_without_gradient(arm_erd):
    cfg = dataclasses.replace(P.pretrain, objective="self-predictive", ema=0.25)
    tr = Transitions.from_erd(arm_erd.prefix(500), "unrelated")
    model = pretrain.build_model(2, 18, 2, P.network, (0, 1), "self-predictive")
    model.train()
    for a, b in zip(model.target.parameters(), model.state.parameters()):
        assert torch.equal(a, b) and not a.requires_grad  # starts as layer 1, never optimised
    opt = pretrain.optimiser(model, cfg)
    assert {id(p) for g in opt.param_groups for p in g["params"]} \
        == {id(p) for n, p in model.named_parameters() if not n.startswith("target.")}
    gens = [torch.Generator().manual_seed(s) for s in (0, 1)]
    for step in range(3):
        batch = tr.batch(tr.indices(gens, 64))
        before = [t.clone() for t in model.target.parameters()]
        want_loss = model_loss_by_hand(model, batch, cfg.reward_weight)
        got = pretrain.model_update(model, opt, batch, cfg, (0, 1), step + 1)
        torch.testing.assert_close(got[:, 0], want_loss, rtol=1e-5, atol=1e-6)
        for t, old, s in zip(model.target.parameters(), before, model.state.parameters()):
            assert t.grad is None
            torch.testing.assert_close(t, old + 0.25 * (s - old), rtol=1e-6, atol=1e-7)
    assert not torch.equal(model.target.linear.weight, model.state.linear.weight)
    torch.testing.assert_close(model.target.norm.running_mean, model.state.norm.running_mean)


def model_loss_by_hand(model, b, weight):
    """||s-bar(o') - s_hat||^2 + weight (r - r_hat)^2, batch statistics throughout, s-bar the copy."""
    with torch.no_grad():
        def bn(layer, x):
            m, v = x.mean(1, keepdim=True), x.var(1, unbiased=False, keepdim=True)
            return (x - m) / torch.sqrt(v + 1e-5) * layer.norm.weight + layer.norm.bias

        def s(layer, o):
            return torch.relu(torch.baddbmm(layer.linear.bias, bn(layer, o), layer.linear.weight))
        h = torch.relu(model.hidden(torch.cat((s(model.state, b.obs), b.action), -1)))
        s_hat, r_hat = model.next_state(h), model.reward(h).squeeze(-1)
        return ((s(model.target, b.next_obs) - s_hat).square().sum(-1).mean(-1)
                + weight * (b.reward - r_hat).square().mean(-1))


def test_collapse_probe_flags_a_layer_whose_units_are_all_equal():
    rng = np.random.default_rng(2)
    full = rng.standard_normal((500, 100))
    got = probe.collapse(full)
    assert got["rank_0.001"] == got["rank_0.1"] == 100 and 1 < got["condition"] < 10
    one = np.repeat(np.abs(rng.standard_normal((500, 1))), 100, axis=1)  # every unit the same signal
    got = probe.collapse(one)
    assert (got["rank_0.001"], got["rank_0.01"], got["rank_0.1"]) == (1, 1, 1)
    assert got["condition"] is None or got["condition"] > 1e6
    assert probe.collapse(np.zeros((50, 100))) == {"rank_0.001": 0, "rank_0.01": 0, "rank_0.1": 0,
                                                  "condition": None}
    low = full[:, :3] @ rng.standard_normal((3, 100))  # three directions
    assert probe.collapse(low)["rank_0.001"] == 3


def test_a_sale_layer_keeps_avg_l1_norm_in_actor_critic_and_policy_file(arm_erd, tmp_path):
    from mlddpg.learn import policy_file
    from mlddpg.learn.nets import avg_l1_norm

    cfg = dataclasses.replace(P.pretrain, steps=20, objective="sale")
    res = pretrain.fit(arm_erd.prefix(1000), "unrelated", (0, 1), cfg, P.network)
    o = Transitions.from_erd(arm_erd.prefix(1000), "unrelated").obs[:50].expand(2, -1, -1)
    res.model.eval()
    with torch.no_grad():
        z = res.model.state(o)
        torch.testing.assert_close(z.abs().mean(-1), torch.ones(2, 50))  # AvgL1Norm: mean |z_i| = 1
        torch.testing.assert_close(z, avg_l1_norm(res.model.state.pre_activation(o)))
    assert (z < 0).any()  # not a relu output
    b = Transitions.from_erd(arm_erd.prefix(1000), "unrelated").batch(torch.arange(64).expand(2, -1))
    model = copy.deepcopy(res.model).train()  # (a training-mode pass moves batch-norm statistics)
    with torch.no_grad():  # the loss by hand: || head([z(o), a]) - z(o') ||^2, batch statistics
        def z_of(o):
            m, v = o.mean(1, keepdim=True), o.var(1, unbiased=False, keepdim=True)
            x = (o - m) / torch.sqrt(v + 1e-5) * model.state.norm.weight + model.state.norm.bias
            return avg_l1_norm(torch.baddbmm(model.state.linear.bias, x, model.state.linear.weight))
        pred = model.head(torch.cat((z_of(b.obs), b.action), -1))
        want = (z_of(b.next_obs) - pred).square().sum(-1).mean(-1)
        got = pretrain.objective("sale").loss(model, b, cfg)[0]
    torch.testing.assert_close(got, want, rtol=1e-5, atol=1e-6)
    blob = {"state_dict": res.model.state_dict(), "seeds": [0, 1], "network": to_dict(P.network)}
    weights = pretrain.layer1_weights(blob, (0, 1), P.network)
    lr = ddpg.make_learner(18, 2, (0, 1), P.network, P.train, weights)
    for net in (lr.actor, lr.critic, lr.actor_target, lr.critic_target):
        assert net.state.avg_l1 and not net.state.training
        with torch.no_grad():
            torch.testing.assert_close(net.state(o), z)
    from mlddpg.runs.spec import RunSpec

    spec = RunSpec("arm2", "mlddpg", "unrelated", (0, 1), "erd.npz", 1000, "m.pt", "sale")
    record = {"train": to_dict(P.train), "network": to_dict(P.network), "plant": {}, "engine": {}}
    policy_file.save_policy(tmp_path / "policy.pt", spec, record, lr.actor, lr.critic,
                            np.zeros(2), np.ones(2))
    back = policy_file.load_policy(tmp_path)
    with torch.no_grad():
        torch.testing.assert_close(back.actor.state(o), z)
        torch.testing.assert_close(back.actor.greedy()(o[:, :1]), lr.actor.eval()(o[:, :1]))


def test_windows_never_cross_an_episode_boundary():
    ep = torch.tensor([0, 0, 0, 1, 1, 2, 2, 2, 2])
    n = len(ep)
    tr = Transitions(torch.zeros(n, 2), torch.zeros(n, 1), torch.zeros(n), torch.zeros(n, 2), torch.zeros(n),
                     np.zeros(1), np.ones(1), ep)
    assert tr.window_starts(3).tolist() == [0, 5, 6]
    assert tr.window_starts(1).tolist() == list(range(n))
    assert len(tr.window_starts(5)) == 0
    gens = [torch.Generator().manual_seed(s) for s in (0, 1)]
    cfg = dataclasses.replace(P.pretrain, batch_size=200, horizon=3)
    idx = pretrain.sample(tr, gens, cfg, pretrain.window_rows(tr, cfg))
    assert idx.shape == (2, 200, 3)
    assert (ep[idx] == ep[idx[..., :1]]).all() and (idx[..., 1:] - idx[..., :-1] == 1).all()
    assert set(idx[..., 0].flatten().tolist()) == {0, 5, 6}


def test_multistep_at_horizon_one_is_l_m_plus_a_termination_term(arm_erd):
    from mlddpg.learn.objectives import multistep_loss

    cfg = dataclasses.replace(P.pretrain, objective="multistep", horizon=1)
    tr = Transitions.from_erd(arm_erd.prefix(500), "unrelated")
    model = pretrain.build_model(2, 18, 2, P.network, (0, 1), "multistep").train()
    gens = [torch.Generator().manual_seed(s) for s in (0, 1)]
    idx = pretrain.sample(tr, gens, cfg, pretrain.window_rows(tr, cfg))
    assert idx.shape == (2, 64, 1)
    with torch.no_grad():
        loss, first, reward = multistep_loss(model, tr.batch(idx), cfg)
        want, state_term, reward_term = pretrain.model_loss(model, *tr.batch(idx[..., 0])[:4],
                                                            cfg.reward_weight, False)
    bce = torch.nn.functional.softplus(model.step(model.state(tr.batch(idx[..., 0]).obs),
                                                  tr.batch(idx[..., 0]).action)[2]).mean(-1)
    torch.testing.assert_close(reward, reward_term, rtol=1e-5, atol=1e-6)
    torch.testing.assert_close(first, state_term + bce, rtol=1e-5, atol=1e-6)  # no terminations: BCE vs 0
    torch.testing.assert_close(loss, want + bce, rtol=1e-5, atol=1e-6)
