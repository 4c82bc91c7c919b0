import dataclasses

import numpy as np
import pytest
import torch
from killing import Kill, kill_after

from mlddpg.common.errors import DataError, TrainingDiverged
from mlddpg.common.schema import to_dict
from mlddpg.common.seeding import parse_seeds, torch_generator
from mlddpg.config.params import NetworkConfig, Params
from mlddpg.data import collect
from mlddpg.data.replay import Transitions
from mlddpg.evaluate.during_training import CurveEvaluator
from mlddpg.learn import ddpg, pretrain, trainer
from mlddpg.learn.nets import Actor, Critic, ModelNetwork, frozen_stats, select_seeds
from mlddpg.learn.trainer import Run
from mlddpg.runs.spec import RunSpec

P = Params()
NET = P.network


def _cfg(**kw):
    return dataclasses.replace(P.train, **kw)


@pytest.fixture(scope="module")
def tr(arm_erd):
    return Transitions.from_erd(arm_erd, "redundant")


def _gens(seeds):
    return [torch_generator(s, "t") for s in seeds]


def _step(lr, tr, cfg):
    return ddpg.learning_step(lr, tr.batch(tr.indices(lr.gens, cfg.batch_size)), cfg)


def test_network_shapes_table1():
    k, b = 3, 64
    for obs_dim in (18, 24):
        o, a = torch.randn(k, b, obs_dim), torch.randn(k, b, 2)
        args = (k, obs_dim, 2, 100, _gens(range(k)), True, 0.01)
        assert Actor(*args)(o).shape == (k, b, 2)
        assert Critic(*args)(o, a).shape == (k, b)
        s_next, r = ModelNetwork(*args)(o, a)
        assert s_next.shape == (k, b, 100) and r.shape == (k, b)
        assert Actor(*args).state.linear.weight.shape == (k, obs_dim, 100)


def test_scaled_actions(arm_erd, tr):
    a = tr.action.numpy()
    np.testing.assert_allclose(a.mean(0), 0, atol=1e-5)
    np.testing.assert_allclose(a.std(0), 1, atol=1e-4)


def test_saturation_penalty():
    a = torch.tensor([[[0.0, 4.99], [-5.0, 5.0], [6.0, -7.0], [-5.5, 8.0]]])
    np.testing.assert_allclose(ddpg.saturation_penalty(a, 5.0).numpy(), [[0, 0, 1 + 4, 0.25 + 9]])
    # in the actor loss it enters with lambda_a: loss(50) - loss(0) = 50 * mean penalty
    k = 1
    actor = Actor(k, 3, 2, 8, _gens([0]), False, 0.01)
    critic = Critic(k, 3, 2, 8, _gens([1]), False, 0.01)
    with torch.no_grad():
        actor.out.bias[:] = torch.tensor([7.0, -5.0])
        actor.out.weight.zero_()
    o = torch.randn(1, 16, 3)
    diff = ddpg.actor_loss(actor, critic, o, 50.0, 5.0) - ddpg.actor_loss(actor, critic, o, 0.0, 5.0)
    assert diff.item() == pytest.approx(50 * 4.0, rel=1e-6)


def test_soft_update_with_batch_norm_stats():
    online = Critic(2, 5, 2, 16, _gens([0, 1]), True, 0.01)
    target = Critic(2, 5, 2, 16, _gens([7, 8]), True, 0.01)
    with torch.no_grad():
        online.state.norm.running_mean.normal_()
        online.state.norm.running_var.uniform_(0.5, 2)
    before = {k: v.clone() for k, v in target.state_dict().items()}
    ddpg.soft_update(target, online, 0.0)
    for k, v in target.state_dict().items():
        assert torch.equal(v, before[k]), k
    ddpg.soft_update(target, online, 0.25)
    for k, v in target.state_dict().items():
        torch.testing.assert_close(v, 0.75 * before[k] + 0.25 * online.state_dict()[k])
    ddpg.soft_update(target, online, 1.0)
    for k, v in target.state_dict().items():
        torch.testing.assert_close(v, online.state_dict()[k])
    assert "state.norm.running_mean" in target.state_dict()


@pytest.mark.slow
def test_model_loss_falls(arm_erd):
    cfg = dataclasses.replace(P.pretrain, steps=400, log_interval=50)
    res = pretrain.fit(arm_erd, "unrelated", (0, 1), cfg, NET)
    for seed in (0, 1):
        c = res.curve[res.curve[:, 1] == seed]
        assert c[-1, 2] < 0.3 * c[0, 2], c[:, 2]
        assert c[-1, 4] < 0.2 * c[0, 4]  # the reward head learns too


def _reference_model_loss(model, o, a, r, o2, reward_weight, detach):
    """L_m written out: ||s' - s_hat'||^2 + lambda_m (r - r_hat)^2, batch mean, with the target
    s' = layer 1 (o') (batch statistics, running ones untouched) detached or not."""
    s_hat, r_hat = model(o, a)
    with frozen_stats(model):
        target = model.state(o2)
    if detach:
        target = target.detach()
    return ((target - s_hat).square().sum(-1) + reward_weight * (r - r_hat).square()).mean(-1)


def _grads(model, loss):
    return dict(zip([n for n, _ in model.named_parameters()],
                    torch.autograd.grad(loss.sum(), list(model.parameters()), allow_unused=True)))


def test_model_target_gradient_parameter(arm_erd):
    """target_gradient=False is L_m with the target detached (stop-gradient); True lets the
    gradient through the target too, and only layer 1 (which computes the target) sees it."""
    tr = Transitions.from_erd(arm_erd, "unrelated")
    model = pretrain.build_model(2, 18, 2, NET, [0, 1])
    o, a, r, o2, _ = tr.batch(tr.indices(_gens([0, 1]), 64))
    ref = {d: _reference_model_loss(model, o, a, r, o2, 10.0, d) for d in (True, False)}
    ref_grads = {d: _grads(model, loss) for d, loss in ref.items()}
    got_grads = {}
    for flag, detached in ((False, True), (True, False)):
        loss, state_term, reward_term = pretrain.model_loss(model, o, a, r, o2, 10.0, flag)
        torch.testing.assert_close(loss, ref[detached])
        torch.testing.assert_close(loss, state_term + 10.0 * reward_term)
        got_grads[flag] = _grads(model, loss)
        for name, g in got_grads[flag].items():
            torch.testing.assert_close(g, ref_grads[detached][name], msg=f"{flag} {name}")
    differ = {n for n, g in got_grads[False].items() if not torch.allclose(g, got_grads[True][n])}
    assert differ == {n for n, _ in model.named_parameters() if n.startswith("state.")}, differ


@pytest.fixture(scope="module")
def model_blob(arm_erd):
    cfg = dataclasses.replace(P.pretrain, steps=200)
    res = pretrain.fit(arm_erd, "redundant", (0, 1, 2), cfg, NET)
    return {"state_dict": res.model.state_dict(), "seeds": [0, 1, 2],
            "network": to_dict(NET)}


def test_mlddpg_first_layer_copied_and_frozen(tr, model_blob):
    layer = pretrain.layer1_weights(model_blob, [2, 0], NET)
    cfg = _cfg(steps=30)
    lr = ddpg.make_learner(24, 2, (2, 0), NET, cfg, layer)
    for net in (lr.actor, lr.critic):
        for k, v in net.state.state_dict().items():
            assert torch.equal(v, layer[k]), k
    # seed order follows the request: slice 0 is seed 2's model
    torch.testing.assert_close(layer["linear.weight"][0],
                               model_blob["state_dict"]["state.linear.weight"][2])
    before = {n: {k: v.clone() for k, v in m.state_dict().items()} for n, m in lr.modules().items()}
    for _ in range(30):
        _step(lr, tr, cfg)
    for n, m in lr.modules().items():
        after = m.state_dict()
        for k in after:
            if k.startswith("state."):
                assert torch.equal(after[k], before[n][k]), (n, k)
        for k in ("hidden.weight", "out.weight"):
            assert not torch.equal(after[k], before[n][k]), (n, k)


def test_ddpg_first_layer_learns(tr):
    cfg = _cfg()
    lr = ddpg.make_learner(24, 2, (0,), NET, cfg)
    w = lr.critic.state.linear.weight.clone()
    m = lr.critic.state.norm.running_mean.clone()
    for _ in range(5):
        _step(lr, tr, cfg)
    assert not torch.equal(w, lr.critic.state.linear.weight)
    assert not torch.equal(m, lr.critic.state.norm.running_mean)


def test_bn_init_from_data_starts_online_and_target_statistics_at_the_erd(tr):
    """network.bn_init: data puts the running statistics of every learned layer 1 (actor,
    critic and their targets) at the ERD's input mean and variance; unit leaves (0, 1)."""
    cfg = _cfg()
    unit = ddpg.make_learner(24, 2, (0, 1), NET, cfg, obs=tr.obs)
    data_net = dataclasses.replace(NET, bn_init="data")
    data = ddpg.make_learner(24, 2, (0, 1), data_net, cfg, obs=tr.obs)
    for name, m in data.modules().items():
        norm = m.state.norm
        torch.testing.assert_close(norm.running_mean[1, 0], tr.obs.mean(0), msg=name)
        torch.testing.assert_close(norm.running_var[0, 0], tr.obs.var(0), msg=name)
        assert torch.equal(unit.modules()[name].state.norm.running_var, torch.ones(2, 1, 24))
    # the weights are the same draw either way: only the statistics differ
    assert torch.equal(unit.actor.out.weight, data.actor.out.weight)
    layer = {k: v for k, v in unit.actor.state.state_dict().items()}
    ml = ddpg.make_learner(24, 2, (0, 1), data_net, cfg, layer, obs=tr.obs)
    assert torch.equal(ml.critic_target.state.norm.running_var, layer["norm.running_var"])


def test_seed_alone_agrees_with_seed_in_batch(tr):
    cfg = _cfg()
    alone = ddpg.make_learner(24, 2, (3,), NET, cfg)
    batch = ddpg.make_learner(24, 2, (1, 3, 5), NET, cfg)
    for _ in range(5):
        _step(alone, tr, cfg)
        _step(batch, tr, cfg)
    for name, m in alone.modules().items():
        a, b = m.state_dict(), select_seeds(batch.modules()[name], [1])
        for k in a:
            torch.testing.assert_close(a[k], b[k], rtol=1e-5, atol=1e-6)
    other = select_seeds(batch.actor, [0])
    assert not torch.allclose(other["out.weight"], alone.actor.state_dict()["out.weight"])


def _spec(cfg, seeds=(0, 1), algo="ddpg", obs="redundant"):
    return Run(RunSpec("arm2", algo, obs, seeds, "erd.npz", 3000), cfg, NET, to_dict(P.arm2))


def _train(run, tr, out, layer=None, resume=False, progress=None):
    """trainer.train with the learning curve evaluated on the arm, as the CLI builds it."""
    c = run.train
    ev = CurveEvaluator("arm2", P, run.spec.obs_type, run.spec.seeds, tr.action_mean, tr.action_std,
                        c.gamma, c.saturation_bound, workers=c.eval_workers)
    return trainer.train(run, tr, ev, out, layer, resume=resume, progress=progress)


def test_kill_and_resume_is_bit_identical(tr, tmp_path):
    cfg = _cfg(steps=50, eval_interval=10, checkpoint_interval=20)
    _train(_spec(cfg), tr, tmp_path / "full")
    with pytest.raises(Kill):
        _train(_spec(cfg), tr, tmp_path / "cut", progress=kill_after(47))
    ck = torch.load(tmp_path / "cut" / "checkpoint.pt", weights_only=True)
    assert ck["step"] == 40 and not (tmp_path / "cut" / "policy.pt").exists()
    _train(_spec(cfg), tr, tmp_path / "cut", resume=True)
    a = torch.load(tmp_path / "full" / "policy.pt", weights_only=True)
    b = torch.load(tmp_path / "cut" / "policy.pt", weights_only=True)
    for part in ("actor", "critic"):
        for k in a[part]:
            assert torch.equal(a[part][k], b[part][k]), (part, k)
    assert (tmp_path / "full" / "curve.csv").read_text() == (tmp_path / "cut" / "curve.csv").read_text()
    assert len((tmp_path / "full" / "curve.csv").read_text().splitlines()) == 1 + 5 * 2


def test_resume_refuses_a_damaged_checkpoint(tr, tmp_path):
    (tmp_path / "checkpoint.pt").write_bytes(b"not a checkpoint")
    with pytest.raises(DataError, match="unreadable checkpoint"):
        _train(_spec(_cfg(steps=10)), tr, tmp_path, resume=True)


def test_resume_refuses_other_config(tr, tmp_path):
    cfg = _cfg(steps=20, eval_interval=10, checkpoint_interval=10)
    _train(_spec(cfg), tr, tmp_path)
    from mlddpg.common.errors import DataError

    with pytest.raises(DataError, match="different run configuration"):
        _train(_spec(_cfg(steps=20, eval_interval=10, checkpoint_interval=10, tau=0.5)), tr,
               tmp_path, resume=True)


def test_non_finite_loss_names_seed_and_step(tr, tmp_path, monkeypatch):
    cfg = _cfg(steps=40, eval_interval=10, checkpoint_interval=10)
    real, calls = ddpg.learning_step, [0]

    def poisoned(lr, tr_, cfg_):
        calls[0] += 1
        if calls[0] == 25:
            with torch.no_grad():
                lr.critic.hidden.weight[1].fill_(float("nan"))
        return real(lr, tr_, cfg_)

    monkeypatch.setattr(ddpg, "learning_step", poisoned)
    with pytest.raises(TrainingDiverged, match="seed 7 at learning step 25"):
        _train(_spec(cfg, seeds=(4, 7)), tr, tmp_path)
    ck = torch.load(tmp_path / "checkpoint.pt", weights_only=True)
    assert ck["step"] == 20
    assert all(torch.isfinite(v).all() for v in ck["learner"]["critic"].values())


def test_parse_seeds():
    assert parse_seeds("0-4") == (0, 1, 2, 3, 4)
    assert parse_seeds("1,3, 7") == (1, 3, 7)
    assert parse_seeds("0-2,9") == (0, 1, 2, 9)
    from mlddpg.common.errors import UserError

    for bad in ("a", "3-1", "1,1", "-1", ""):
        with pytest.raises(UserError):
            parse_seeds(bad)


def test_network_config_mismatch_is_refused(model_blob):
    from mlddpg.common.errors import DataError

    with pytest.raises(DataError, match="network"):
        pretrain.layer1_weights(model_blob, [0], NetworkConfig(hidden=50))
    with pytest.raises(DataError, match="no pre-trained model for seed 9"):
        pretrain.layer1_weights(model_blob, [0, 9], NET)


@pytest.mark.slow
@pytest.mark.parametrize("algo", ["ddpg", "mlddpg"])
def test_short_run_learns(algo, tmp_path):
    """A real learning test on a small budget: 10 episodes of data, 2,000 steps, tau = 1e-2."""
    from mlddpg.evaluate.rollout import Evaluator

    data = collect.collect(P, "arm2", 10000, seed=0)
    tr = Transitions.from_erd(data, "unrelated")
    seeds = (0, 1)
    layer = None
    if algo == "mlddpg":
        res = pretrain.fit(data, "unrelated", seeds, dataclasses.replace(P.pretrain, steps=1000), NET)
        layer = pretrain.layer1_weights({"state_dict": res.model.state_dict(), "seeds": list(seeds),
                                      "network": to_dict(NET)}, seeds, NET)
    cfg = _cfg(steps=2000, eval_interval=500, checkpoint_interval=2000, tau=0.01)
    untrained = ddpg.make_learner(18, 2, seeds, NET, cfg, layer)
    ev = Evaluator("arm2", P, "unrelated", seeds, tr.action_mean, tr.action_std)
    before = ev.rollout(untrained.actor).reward.sum(1)
    _train(_spec(cfg, seeds, algo, "unrelated"), tr, tmp_path, layer)
    curve = np.loadtxt(tmp_path / "curve.csv", delimiter=",", skiprows=1)
    final = curve[curve[:, 0] == 2000, 2]
    assert np.all(before < -450), before  # the untrained policy leaves the tip ~0.55 m off
    assert final.mean() > 0.6 * before.mean(), (before, final)


@pytest.mark.slow
def test_background_evaluation_matches_inline(tr, tmp_path):
    """eval_workers = 1 evaluates the same snapshots in a second process: the same curve."""
    curves = []
    for workers in (0, 1):
        cfg = _cfg(steps=120, eval_interval=20, checkpoint_interval=50, eval_workers=workers)
        out = tmp_path / f"w{workers}"
        _train(_spec(cfg, seeds=(0, 3)), tr, out)
        curves.append((out / "curve.csv").read_text())
    assert curves[0] == curves[1] and len(curves[0].splitlines()) == 1 + 6 * 2
