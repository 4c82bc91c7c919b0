"""Online ML-DDPG (`mlddpg train --online`): data that grows by one transition per seed per
step, seeds independent of their batch, exact resume with the buffers, and learning."""

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest
import torch
from killing import Kill, kill_after
from typer.testing import CliRunner

from mlddpg import cli
from mlddpg.build import online_run as online_build
from mlddpg.config.params import Params, load_params
from mlddpg.data import erd
from mlddpg.evaluate.during_training import CurveEvaluator
from mlddpg.learn import ddpg, trainer
from mlddpg.learn.policy_file import load_policy

ROOT = Path(__file__).resolve().parents[1]


def _params(base: Params | None = None, **train) -> Params:
    p = base or Params()
    return dataclasses.replace(
        p, pretrain=dataclasses.replace(p.pretrain, steps=50),
        online=dataclasses.replace(p.online, warmup=200, model_sync=10),
        train=dataclasses.replace(p.train, **({"steps": 30, "eval_interval": 10,
                                                "checkpoint_interval": 10, "tau": 0.01} | train)))


def _build(p: Params, algo: str = "mlddpg", seeds: str = "0-1", obs: str = "unrelated",
           objective: str = "predictive"):
    d = dataclasses.replace(p.train_defaults, algo=algo, seeds=seeds, obs=obs)
    b = online_build.online_run(p, d, p.train, "arm2", None, p, None, None, objective)
    return b.run, b.params, b.source, b.layer1, b.fields


def _train(p, out, algo="mlddpg", seeds="0-1", progress=None, resume=False):
    run, run_params, source, layer, _ = _build(p, algo, seeds)
    c = run.train
    ev = CurveEvaluator("arm2", run_params, run.spec.obs_type, run.spec.seeds, source.action_mean,
                        source.action_std, c.gamma, c.saturation_bound)
    trainer.train(run, source, ev, out, layer, resume=resume, progress=progress)
    return source


def test_data_grows_by_one_transition_per_seed_per_step_and_a_seed_alone_equals_its_batch(tmp_path):
    p = _params()
    both = _train(p, tmp_path / "both")
    assert both.data.n == 200 + 30
    for k in range(2):
        seed_erd = both.data.erd(k)
        assert seed_erd.size == 230 and seed_erd.meta["seed"] == k
        # the first 200 are the seed's own warm-up: `mlddpg collect --seed k`'s first 200
        np.testing.assert_array_equal(np.diff(seed_erd.arrays["step"][200:]), 1)
    assert not np.array_equal(both.data.arrays["action"][0, 200:], both.data.arrays["action"][1, 200:])
    alone = _train(p, tmp_path / "alone", seeds="1")
    np.testing.assert_allclose(alone.data.arrays["action"][0, :230], both.data.arrays["action"][1, :230],
                               rtol=1e-5, atol=1e-6)
    a = _curve(tmp_path / "alone")
    b = _curve(tmp_path / "both")
    np.testing.assert_allclose(a[:, 2], b[b[:, 1] == 1][:, 2], rtol=1e-5)


def test_kill_and_resume_is_bit_identical_buffers_and_model_included(tmp_path):
    p = _params()
    full = _train(p, tmp_path / "full")
    with pytest.raises(Kill):
        _train(p, tmp_path / "cut", progress=kill_after(27))
    resumed = _train(p, tmp_path / "cut", resume=True)
    for name, arr in full.data.arrays.items():
        np.testing.assert_array_equal(arr[:, :full.data.n], resumed.data.arrays[name][:, :full.data.n],
                                      err_msg=name)
    assert (tmp_path / "full" / "curve.csv").read_bytes() == (tmp_path / "cut" / "curve.csv").read_bytes()
    pa = torch.load(tmp_path / "full" / "policy.pt", weights_only=True)["actor"]
    pb = torch.load(tmp_path / "cut" / "policy.pt", weights_only=True)["actor"]
    assert all(torch.equal(pa[k], pb[k]) for k in pa)
    for k, v in full.model.state_dict().items():
        assert torch.equal(v, resumed.model.state_dict()[k]), k


def test_the_model_keeps_learning_and_reaches_actor_and_critic_at_each_sync(tmp_path):
    """ML-DDPG online: between syncs layer 1 stays frozen in all four networks; at a sync it
    becomes the model's current layer 1."""
    p = _params(steps=10)
    run, run_params, source, layer, _ = _build(p)
    before = {k: v.clone() for k, v in source.model.state.state_dict().items()}
    lr = ddpg.make_learner(source.obs.shape[-1], source.action_dim(), run.spec.seeds, p.network,
                            run.train, layer, source.obs)
    for step in range(9):
        source.advance(lr, step)
    assert not torch.equal(source.model.state.linear.weight, before["linear.weight"])
    assert torch.equal(lr.critic_target.state.linear.weight, before["linear.weight"])
    source.advance(lr, 9)  # the 10th step: a sync
    for net in lr.modules().values():
        assert torch.equal(net.state.linear.weight, source.model.state.linear.weight)
        assert not net.state.linear.weight.requires_grad


def test_cli_online_writes_each_seed_s_data_as_an_erd(tmp_path, params_file):
    out = tmp_path / "run"
    r = CliRunner().invoke(cli.app, ["train", "--online", "--algo", "ddpg", "--seeds", "0-1",
                                     "--steps", "20", "--warmup", "100", "--eval-interval", "10",
                                     "--out", str(out), "--params", str(params_file)])
    assert r.exit_code == 0, r.output
    for seed in (0, 1):
        data = erd.load(out / f"data-s{seed}.npz")
        assert data.size == 120 and data.meta["seed"] == seed
        assert set(data.meta["obs_dims"]) >= {"unrelated", "redundant"}
    bad = CliRunner().invoke(cli.app, ["train", "--online", "--algo", "mlddpg-random", "--out",
                                       str(tmp_path / "x"), "--params", str(params_file)])
    assert bad.exit_code == 2 and "--online trains ddpg or mlddpg" in bad.output
    both = CliRunner().invoke(cli.app, ["train", "--online", "--replay", str(out), "--params",
                                        str(params_file)])
    assert both.exit_code == 2 and "no --online, --data, --model" in both.output
    (tmp_path / "offline").mkdir()
    spec = json.loads((out / "run.json").read_text())
    spec.pop("online")
    (tmp_path / "offline" / "run.json").write_text(json.dumps(spec))
    not_online = CliRunner().invoke(cli.app, ["train", "--replay", str(tmp_path / "offline"),
                                              "--params", str(params_file)])
    assert not_online.exit_code == 2 and "is no `mlddpg train --online` run" in not_online.output
    for args, says in ((["--seeds", "2"], "ran seeds [0, 1], not 2"),
                       (["--obs", "state"], "--replay learns from observations")):
        r = CliRunner().invoke(cli.app, ["train", "--replay", str(out), "--algo", "ddpg", *args,
                                         "--params", str(params_file)])
        assert r.exit_code == 2 and says in r.output, r.output
    # a folder whose data another run overwrote is refused, not learned from
    erd.save(erd.load(out / "data-s0.npz").prefix(100), out / "data-s1.npz")
    stale = CliRunner().invoke(cli.app, ["train", "--replay", str(out), "--algo", "ddpg",
                                         "--params", str(params_file)])
    assert stale.exit_code == 2 and "data-s1.npz holds 100 transitions of seed 0" in stale.output
    # --force starts over: the earlier run's data go with its other files
    again = CliRunner().invoke(cli.app, ["train", "--online", "--algo", "ddpg", "--seeds", "0",
                                         "--steps", "10", "--warmup", "100", "--eval-interval", "10",
                                         "--force", "--out", str(out), "--params", str(params_file)])
    assert again.exit_code == 0, again.output
    assert sorted(f.name for f in out.glob("data-s*.npz")) == ["data-s0.npz"]


def test_batch_norm_starts_each_seed_from_its_own_data():
    """network.bn_init: data with per-seed data (K, N, n): seed k's running statistics are its
    own data's, so a seed does not depend on the seeds beside it."""
    from mlddpg.learn.nets import Layer1

    gens = [torch.Generator().manual_seed(s) for s in (0, 1)]
    layer = Layer1(2, 3, 4, gens, True, 0.01)
    obs = torch.stack([torch.zeros(50, 3), torch.arange(150.0).reshape(50, 3)])
    layer.start_stats(obs)
    np.testing.assert_allclose(layer.norm.running_mean[0, 0], [0, 0, 0])
    np.testing.assert_allclose(layer.norm.running_mean[1, 0], obs[1].mean(0))
    np.testing.assert_allclose(layer.norm.running_var[1, 0], obs[1].var(0))
    layer.start_stats(obs[1])  # (N, n): every seed the same
    np.testing.assert_allclose(layer.norm.running_mean[0, 0], obs[1].mean(0))


@pytest.mark.slow
def test_online_mlddpg_learns_on_the_arm(tmp_path):
    """params.yaml's quick tau, 2 seeds, a 1,000-step warm-up, 4,000 learning steps: the mean of
    the last two evaluations beats the first by at least 25% of its magnitude."""
    q = load_params(ROOT / "params.yaml")
    p = dataclasses.replace(q, online=dataclasses.replace(q.online, warmup=1000),
                            train=dataclasses.replace(q.train, steps=4000, eval_interval=200))
    _train(p, tmp_path / "run")
    curve = _curve(tmp_path / "run")
    mean = np.array([curve[curve[:, 0] == s][:, 2].mean() for s in np.unique(curve[:, 0])])
    first, last = mean[0], mean[-2:].mean()
    assert last - first >= 0.25 * abs(first), mean


def _invoke(*args):
    r = CliRunner().invoke(cli.app, [str(a) for a in args])
    assert r.exit_code == 0, r.output
    return r


def _curve(path: Path) -> np.ndarray:
    return np.loadtxt(path / "curve.csv", delimiter=",", skiprows=1)


@pytest.mark.slow
def test_replay_learns_each_seed_on_its_own_online_data_and_the_report_pairs_them(tmp_path,
                                                                                  params_file):
    """`--replay` trains seed k on the online run's data-s<k>.npz with that run's scaling; the
    report's online section pairs online ML-DDPG with online DDPG and each online run with its
    replay, seed by seed, and its numbers are the curves' own."""
    common = ["--seeds", "0-1", "--steps", "120", "--eval-interval", "20", "--params", params_file]
    online, replay = tmp_path / "online", tmp_path / "replay"
    for algo in ("ddpg", "mlddpg"):
        _invoke("train", "--online", "--algo", algo, "--warmup", "150", "--out",
                online / f"arm2-{algo}", *common)
        _invoke("train", "--replay", online / f"arm2-{algo}", "--algo", algo, "--out",
                replay / f"arm2-{algo}", *common)
    run_json = json.loads((replay / "arm2-mlddpg" / "run.json").read_text())
    assert run_json["online"]["replay_of"] == str(online / "arm2-mlddpg")
    assert run_json["size"] == 270 and run_json["seeds"] == [0, 1]

    # the replay's source holds seed k's own data, scaled as the online run
    p = dataclasses.replace(Params(), pretrain=dataclasses.replace(Params().pretrain, steps=5))
    d = dataclasses.replace(p.train_defaults, algo="ddpg")
    info = json.loads((online / "arm2-ddpg" / "run.json").read_text())
    erds = online_build.replay_erds(online / "arm2-ddpg", info, [0, 1])
    src = online_build.replay_run(p, d, p.train, online / "arm2-ddpg", erds, p, [0, 1], "unrelated",
                                  "predictive").source
    for k in (0, 1):
        own = erd.load(online / "arm2-ddpg" / f"data-s{k}.npz")
        np.testing.assert_array_equal(src.data.arrays["action"][k, :src.data.n], own.arrays["action"])
    pol = load_policy(online / "arm2-ddpg")
    np.testing.assert_array_equal(src.action_mean, pol.action_mean)
    assert not np.array_equal(own.action_std, pol.action_std)  # not the final data's statistics

    rep, short = tmp_path / "report", tmp_path / "short.yaml"
    short.write_text("report: {final_steps: 60}\n")  # the final window: the last 3 evaluations
    _invoke("report", "--runs", f"{online},{replay}", "--out", rep, "--no-probe", "--params", short)
    text, m = (rep / "report.md").read_text(), json.loads((rep / "metrics.json").read_text())
    assert "## Online learning" in text and (rep / "figures" / "online-arm2.png").stat().st_size > 0
    node = m["online"]["arm2"]["unrelated"]
    assert set(node["paired"]) == {"online/mlddpg - online/ddpg", "online/ddpg - replay/ddpg",
                                   "online/mlddpg - replay/mlddpg"}
    def final(path):
        c = _curve(path)
        return np.array([c[c[:, 1] == s][-3:, 2].mean() for s in (0, 1)])

    n = int(m["online"]["arm2"]["unrelated"]["online/ddpg"]["n_seeds"])
    assert n == 2
    diff = final(online / "arm2-ddpg") - final(replay / "arm2-ddpg")
    got = node["paired"]["online/ddpg - replay/ddpg"]["raw_final_return"]["mean"]
    assert got == pytest.approx(diff.mean(), rel=1e-9)
    assert node["online/ddpg"]["data_per_seed"] == 270 and node["replay/ddpg"]["data_per_seed"] == 270

    # a replay with other learning hyperparameters is another setting: reported, not paired
    other = tmp_path / "other"
    _invoke("train", "--replay", online / "arm2-ddpg", "--algo", "ddpg", "--tau", "0.5", "--out",
            other / "arm2-ddpg", *common)
    _invoke("report", "--runs", f"{online},{other}", "--out", tmp_path / "rep2", "--no-probe",
            "--params", short)
    m2 = json.loads((tmp_path / "rep2" / "metrics.json").read_text())["online"]["arm2"]["unrelated"]
    pairs = {p for setting in m2.values() for p in setting.get("paired", {})}
    assert len(m2) == 2 and pairs == {"online/mlddpg - online/ddpg"}


@pytest.mark.slow
@pytest.mark.parametrize("env", ["octopus", "Pendulum-v1"])
def test_online_and_replay_run_on_the_octopus_and_a_gymnasium_env(tmp_path, params_file, env):
    """Every plant kind: a registered MuJoCo plant with its own task (the octopus) and any
    Gymnasium env; the data grow by one transition per seed per step and a replay reads them."""
    out, rep = tmp_path / "online", tmp_path / "replay"
    common = ["--algo", "mlddpg", "--steps", "30", "--eval-interval", "15", "--params", params_file]
    _invoke("train", "--online", "--env", env, "--seeds", "0-1", "--warmup", "60", "--out", out, *common)
    for seed in (0, 1):
        data = erd.load(out / f"data-s{seed}.npz")
        assert data.size == 90 and data.meta["env"] == env and data.meta["seed"] == seed
    _invoke("train", "--replay", out, "--out", rep, *common)
    assert json.loads((rep / "run.json").read_text())["size"] == 90
    assert _curve(rep).shape[0] == 2 * 2  # 2 evaluations x 2 seeds


@pytest.mark.parametrize("objective", ["predictive", "self-predictive"])
def test_the_compiled_model_update_equals_the_eager_one(objective):
    """Online ML-DDPG's model update on the compiled engine (one graph: the objective's loss,
    its autograd gradient, learn.optim.Adam, the objective's after_step) follows the eager
    update of the same function over 5 steps (tests/test_update.py checks learn.optim.Adam
    against torch.optim.Adam)."""
    from mlddpg.learn.engine import Engine
    sources = [_build(_params(), objective=objective)[2] for _ in range(2)]
    start = {k: v.clone() for k, v in sources[0].model.state_dict().items()}
    for k, v in sources[1].model.state_dict().items():
        assert torch.equal(v, start[k]), k   # the same pre-trained start
    sources[1].set_engine(Engine(compiled=True, threads=1))
    for s in sources:
        s.fit_model(5, first=51)
    eager, compiled = (s.model.state_dict() for s in sources)
    assert not torch.equal(eager["state.linear.weight"], start["state.linear.weight"])
    for k in eager:
        torch.testing.assert_close(compiled[k], eager[k], rtol=1e-5, atol=1e-6, msg=k)
