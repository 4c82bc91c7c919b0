"""TD3 and TD3+BC as learners (learn/td3.py): both engines equal a plain autograd reference
step over the named losses, the actor waits policy_delay steps, the smoothed target action is
clipped, and the CLI takes --learner (an unknown one is one line, exit 2)."""

import copy
import dataclasses
import json

import pytest
import torch
from typer.testing import CliRunner

from mlddpg.cli import app
from mlddpg.config.params import Params
from mlddpg.learn import ddpg, learners, pretrain, td3
from mlddpg.learn.engine import Engine

P = Params()
NET = P.network
CFG = dataclasses.replace(P.train, tau=0.05)


@pytest.fixture(scope="module")
def tr(terminal_tr):
    return terminal_tr


def _reference(lr, opts, batch, noise, update_actor: bool, alpha):
    """Plain autograd and torch.optim.Adam through the named losses."""
    critics, targets = (lr.critic, lr.critic2), (lr.critic_target, lr.critic2_target)
    closs = td3.twin_critic_loss(critics, targets, lr.actor_target, batch, noise, CFG.gamma,
                                 CFG.critic_l2, P.td3.noise_clip, CFG.saturation_bound)
    opts[0].zero_grad()
    closs.sum().backward()
    opts[0].step()
    aloss = torch.zeros_like(closs)
    if update_actor:
        if alpha is None:
            aloss = ddpg.actor_loss(lr.actor, lr.critic, batch.obs, CFG.saturation_weight,
                                    CFG.saturation_bound)
        else:
            aloss = td3.td3bc_actor_loss(lr.actor, lr.critic, batch, alpha, CFG.saturation_weight,
                                         CFG.saturation_bound)
        opts[1].zero_grad()
        aloss.sum().backward()
        opts[1].step()
        ddpg.soft_update(lr.actor_target, lr.actor, CFG.tau)
        for t, c in zip(targets, critics):
            ddpg.soft_update(t, c, CFG.tau)
    return closs.detach(), aloss.detach()


@pytest.mark.slow
@pytest.mark.parametrize("name,compiled", [("td3", False), ("td3", True), ("td3bc", True)])
def test_engine_equals_plain_autograd(tr, arm_erd, name, compiled):
    seeds = (0, 5, 9)
    layer = pretrain.random_layer1_weights(arm_erd, "unrelated", seeds, NET) if name == "td3bc" else None
    ref = td3.make_twin_learner(18, 2, seeds, NET, CFG, layer)
    with torch.no_grad():  # start near the saturation bound so the penalty's gradient counts
        ref.actor.out.bias.add_(torch.tensor([5.0, -5.0]))
        ref.actor_target.load_state_dict(ref.actor.state_dict())
    fast = copy.deepcopy(ref)
    opts = [torch.optim.Adam(ref.critic_opt.params, lr=CFG.critic_lr),
            torch.optim.Adam(ref.actor_opt.params, lr=CFG.actor_lr)]
    settings = {"td3": dataclasses.asdict(P.td3)} | ({"td3bc": {"alpha": 2.5}} if name == "td3bc" else {})
    step = getattr(learners, name.upper()).stepper(Engine(compiled=compiled, threads=1), settings)
    gens = [torch.Generator().manual_seed(s) for s in seeds]
    for n in range(1, 6):
        batch = tr.batch(tr.indices(gens, 64))
        noise_gens = [_copy_gen(g) for g in fast.noise_gens]  # the draws the step will make
        cf, af = step(fast, batch, CFG, n)
        ref_noise = torch.stack([torch.randn((64, 2), generator=g) for g in noise_gens]) * 0.2
        cr, ar = _reference(ref, opts, batch, ref_noise, n % 2 == 0, 2.5 if name == "td3bc" else None)
        torch.testing.assert_close(cf, cr, rtol=1e-5, atol=1e-6)
        torch.testing.assert_close(af, ar, rtol=1e-5, atol=1e-6)
        assert torch.equal(af, torch.zeros(3)) == (n % 2 == 1)  # the actor waits a step
    # compiled kernels reorder sums; Adam's first steps move a weight by ~lr whatever the size
    # of its gradient, so rounding on near-zero gradients reaches ~3e-6 in a weight after 5
    # steps (eager agrees to 1e-6; the losses above agree to 1e-5 either way)
    atol = 1e-5 if compiled else 1e-6
    for key, m in ref.modules().items():
        mine = fast.modules()[key].state_dict()
        for k, v in m.state_dict().items():
            torch.testing.assert_close(mine[k], v, rtol=1e-5, atol=atol, msg=f"{key}.{k}")
    if layer is not None:
        assert torch.equal(fast.critic2.state.linear.weight, layer["linear.weight"])


def _copy_gen(g: torch.Generator) -> torch.Generator:
    c = torch.Generator()
    c.set_state(g.get_state())
    return c


def test_the_second_critic_is_its_own_draw_and_the_target_action_is_clipped(tr):
    lr = td3.make_twin_learner(18, 2, (0,), NET, CFG)
    assert not torch.equal(lr.critic.hidden.weight, lr.critic2.hidden.weight)
    assert len(lr.critic_opt.params) == 2 * len(ddpg.make_learner(18, 2, (0,), NET, CFG).critic_opt.params)
    with torch.no_grad():
        lr.actor_target.out.bias.add_(torch.tensor([4.9, -4.9]))
    o2 = tr.next_obs[:64].unsqueeze(0)
    a2 = td3.smoothed_target_action(lr.actor_target, o2, torch.full((1, 64, 2), 3.0), 0.5, 5.0)
    assert a2.max() <= 5.0 and a2.min() >= -5.0
    raw = lr.actor_target(o2)
    torch.testing.assert_close(a2[..., 1], raw[..., 1] + 0.5)  # the noise clipped at c


def test_td3bc_behaviour_cloning_pulls_the_actor_to_the_data(tr):
    """With the data's actions the BC term is 0 at pi = a and grows away from it."""
    lr = td3.make_twin_learner(18, 2, (0,), NET, CFG)
    batch = tr.batch(tr.indices(lr.gens, 64))
    base = td3.td3bc_actor_loss(lr.actor, lr.critic, batch, 2.5, 0.0, 5.0)
    shifted = batch._replace(action=batch.action + 1.0)
    assert td3.td3bc_actor_loss(lr.actor, lr.critic, shifted, 2.5, 0.0, 5.0) > base


def test_train_takes_learner_and_names_the_run_folder(tmp_path, arm_erd_file, params_file,
                                                       monkeypatch):
    monkeypatch.chdir(tmp_path)
    r = CliRunner().invoke(app, ["train", "--algo", "ddpg", "--learner", "td3bc", "--data",
                                 str(arm_erd_file), "--size", "2000", "--seeds", "0", "--steps",
                                 "20", "--eval-interval", "10", "--params", str(params_file)])
    assert r.exit_code == 0, r.output
    run = tmp_path / "data" / "runs" / "arm2-unrelated-2000-ddpg-td3bc"
    info = json.loads((run / "run.json").read_text())
    assert info["learner"] == info["train"]["learner"] == "td3bc" and info["td3bc"] == {"alpha": 2.5}
    bad = CliRunner().invoke(app, ["train", "--learner", "sac", "--data", str(arm_erd_file),
                                   "--params", str(params_file)])
    assert bad.exit_code == 2 and "--learner must be one of ddpg, td3, td3bc, got 'sac'" in bad.output
    assert len(bad.output.strip().splitlines()) == 1


def test_the_report_keeps_another_learner_apart():
    from mlddpg.config.algorithms import label, run_algo

    assert run_algo("mlddpg", None) == run_algo("mlddpg", None, "ddpg") == "mlddpg"
    assert run_algo("mlddpg", "reconstruction", "td3bc") == "mlddpg:reconstruction+td3bc"
    assert label("mlddpg:reconstruction+td3bc") == "ML-DDPG (reconstruction), TD3+BC"
    assert label("ddpg+td3") == "DDPG, TD3" and label("ddpg") == "DDPG"
