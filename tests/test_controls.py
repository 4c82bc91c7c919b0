"""The controls of the reproduction (issue 7): a random frozen layer 1, DDPG on the state."""

import numpy as np
import torch
from typer.testing import CliRunner

from mlddpg.cli import app
from mlddpg.config.params import Params
from mlddpg.data.replay import Transitions
from mlddpg.envs.make import make_builders, make_task
from mlddpg.learn import ddpg, pretrain

NET = Params().network


def test_random_layer_is_frozen_untrained_and_normalised_by_the_data(arm_erd):
    layer = pretrain.random_layer1_weights(arm_erd, "unrelated", [0, 3], NET)
    obs = arm_erd.obs("unrelated")[0]
    np.testing.assert_allclose(layer["norm.running_mean"][1, 0].numpy(), obs.mean(0), atol=1e-5)
    np.testing.assert_allclose(layer["norm.running_var"][1, 0].numpy(), obs.var(0, ddof=1), rtol=1e-4)
    # seeds draw their own layers, and not the actor's initialisation
    assert not torch.equal(layer["linear.weight"][0], layer["linear.weight"][1])
    tr = Transitions.from_erd(arm_erd, "unrelated")
    cfg = Params().train
    lr = ddpg.make_learner(18, 2, (0, 3), NET, cfg, layer)
    plain = ddpg.make_learner(18, 2, (0, 3), NET, cfg)
    assert not torch.equal(plain.actor.state.linear.weight, lr.actor.state.linear.weight)
    for _ in range(20):
        ddpg.learning_step(lr, tr.batch(tr.indices(lr.gens, cfg.batch_size)), cfg)
    for net in (lr.actor, lr.critic):
        for k, v in net.state.state_dict().items():
            assert torch.equal(v, layer[k]), k


def test_state_input_is_the_internal_state(arm_erd):
    for env, dim in (("arm2", 6), ("octopus", 96)):
        task, b = make_task(env, Params(), "eval"), make_builders(env, Params())["state"]
        rng = np.random.default_rng(0)
        task.reset(rng)
        np.testing.assert_array_equal(b.reset(task.parts(), rng), task.state())
        task.step(np.full(task.action_dim, 0.5))
        np.testing.assert_array_equal(b.step(task.parts(), None), task.state())
        assert b.dim == dim
    o, o2 = arm_erd.obs("state")
    np.testing.assert_array_equal(o, arm_erd.arrays["state"])
    assert Transitions.from_erd(arm_erd, "state").obs.shape[1] == 6


def test_control_runs_from_the_cli(arm_erd_file, tmp_path, params_file):
    runner = CliRunner()
    for args in (["--algo", "mlddpg-random", "--obs", "unrelated"], ["--algo", "ddpg", "--obs", "state"]):
        out = tmp_path / args[1] / args[3]
        r = runner.invoke(app, ["train", *args, "--data", str(arm_erd_file), "--size", "2000",
                                "--seeds", "0", "--steps", "20", "--eval-interval", "10", "--out", str(out),
                                "--params", str(params_file)])
        assert r.exit_code == 0, r.output
        assert (out / "policy.pt").exists()


def test_mlddpg_on_the_state_from_the_cli(arm_erd_file, tmp_path, params_file):
    """The control "ML-DDPG on the state": pre-train on the 6-dim state, then train with it."""
    runner = CliRunner()
    model = tmp_path / "arm2-state.pt"
    r = runner.invoke(app, ["pretrain", "--data", str(arm_erd_file), "--obs", "state", "--size", "2000",
                            "--seeds", "0", "--steps", "30", "--out", str(model),
                            "--params", str(params_file)])
    assert r.exit_code == 0, r.output
    blob = torch.load(model, weights_only=True)
    assert blob["obs_type"] == "state" and blob["obs_dim"] == 6
    out = tmp_path / "run"
    r = runner.invoke(app, ["train", "--algo", "mlddpg", "--obs", "state", "--data", str(arm_erd_file),
                            "--size", "2000", "--seeds", "0", "--steps", "20", "--eval-interval", "10",
                            "--model", str(model), "--out", str(out), "--params", str(params_file)])
    assert r.exit_code == 0, r.output
    policy = torch.load(out / "policy.pt", weights_only=True)
    # layer 1 is the pre-trained one, unchanged by training
    for k in ("linear.weight", "linear.bias", "norm.running_mean"):
        assert torch.equal(policy["actor"][f"state.{k}"], blob["state_dict"][f"state.{k}"]), k
