"""A learner control on the same data: Stable-Baselines3's DDPG on an mlddpg ERD prefix.

    .venv-sb3/bin/python studies/controls/sb3_control.py ERD --out DIR
        [--obs unrelated] [--size 30000] [--seeds 0-4] [--steps 40000] [--every 1000]
        [--ours [LABEL=]RUN_DIR ...]

Runs in the SB3 venv (`make bench-sb3-env`, which installs mlddpg beside SB3), never in the
project's. SB3's replay buffer is filled with the ERD's first SIZE transitions (observations
of the chosen type, the plant's actions, rewards, the bootstrap cut only where an episode
terminated) and its DDPG learns from them without touching an environment, with the paper's
hyperparameters: actor lr 1e-4, critic lr 1e-3, tau 1e-3, gamma 0.99, batch 64, two hidden
layers of 100, L2 0.002 on the critic's weight matrices (biases excluded, as in mlddpg).
SB3's own design stays as it is: tanh-bounded actor, the action at the critic's input, no
input normalisation. Every EVERY steps each seed's actor is scored by mlddpg's evaluation
(the fixed evaluation reference of `mlddpg train`'s learning curve, the plant's constants
from the ERD). Writes DIR/curves.json (the returns, seeds x evaluations), DIR/summary.md
(the paper's curve metrics, rise and settling time and R_f, of SB3 beside each ``--ours`` run,
whose curves are read at the same steps) and DIR/curves.png (the seed-mean curves).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from pathlib import Path

os.environ.setdefault("SB3_LOGDIR", tempfile.mkdtemp())

import numpy as np  # noqa: E402
import torch  # noqa: E402
from stable_baselines3 import DDPG  # noqa: E402
from stable_baselines3.common.logger import configure  # noqa: E402

from mlddpg.common.atomic import write_text  # noqa: E402
from mlddpg.config.params import load_params  # noqa: E402
from mlddpg.data.erd import load  # noqa: E402
from mlddpg.envs.make import with_plant  # noqa: E402
from mlddpg.evaluate.rollout import Evaluator  # noqa: E402
from mlddpg.report.figures import mean_curves  # noqa: E402
from mlddpg.report.metrics import curve_metrics, first_reach  # noqa: E402
from mlddpg.report.stats import interval, interval_cell, t_quantile  # noqa: E402
from mlddpg.runs.curve import read_curve  # noqa: E402

PAPER = {"actor_lr": 1e-4, "critic_lr": 1e-3, "tau": 1e-3, "gamma": 0.99, "batch": 64,
         "hidden": [100, 100], "critic_l2": 0.002}


class PaperDDPG(DDPG):
    """SB3's DDPG with the actor's and the critic's learning rates apart (SB3 sets one rate on
    both optimisers before every update; here each keeps its own)."""

    def _update_learning_rate(self, optimizers) -> None:
        pass


def _optimisers(model: DDPG) -> None:
    """Adam per network; the critic's weight matrices get L2 (torch's weight_decay adds
    lambda W to the gradient, the gradient of (lambda / 2) ||W||^2), its biases none."""
    critic = model.critic
    weights = [p for p in critic.parameters() if p.dim() > 1]
    biases = [p for p in critic.parameters() if p.dim() <= 1]
    critic.optimizer = torch.optim.Adam([{"params": weights, "weight_decay": PAPER["critic_l2"]},
                                         {"params": biases, "weight_decay": 0.0}],
                                        lr=PAPER["critic_lr"])
    model.actor.optimizer = torch.optim.Adam(model.actor.parameters(), lr=PAPER["actor_lr"])


def _model(env_space, seed: int, size: int) -> DDPG:
    model = PaperDDPG("MlpPolicy", env_space, learning_rate=PAPER["critic_lr"],
                      batch_size=PAPER["batch"], buffer_size=size, learning_starts=0,
                      tau=PAPER["tau"], gamma=PAPER["gamma"],
                      policy_kwargs={"net_arch": PAPER["hidden"]}, device="cpu", seed=seed)
    model.set_logger(configure(None, []))
    _optimisers(model)
    return model


def _fill(model: DDPG, erd, obs_type: str, size: int) -> None:
    if erd.size < size:
        sys.exit(f"the ERD holds {erd.size} transitions, fewer than --size {size}")
    o, o2 = (x[:size] for x in erd.obs(obs_type))
    a = erd.arrays["action"][:size]
    r = erd.arrays["reward"][:size]
    done = erd.arrays["terminated"][:size].astype(np.float32)
    buf = model.replay_buffer
    buf.observations[:size, 0] = o
    buf.next_observations[:size, 0] = o2
    buf.actions[:size, 0] = model.policy.scale_action(a)
    buf.rewards[:size, 0] = r
    buf.dones[:size, 0] = done
    buf.timeouts[:size, 0] = 0.0
    buf.pos, buf.full = 0, True


class _Policy:
    """mlddpg's evaluation asks an actor for ``greedy()``: SB3's deterministic action in the
    plant's units, returned in the ERD's scaled action space (the evaluator scales it back)."""

    training = False

    def __init__(self, model: DDPG, mean: np.ndarray, std: np.ndarray):
        self.model, self.mean, self.std = model, torch.as_tensor(mean), torch.as_tensor(std)

    def eval(self):
        return self

    def train(self, mode: bool = True):
        return self

    def greedy(self):
        actor = self.model.actor

        @torch.no_grad()
        def act(o: torch.Tensor) -> torch.Tensor:
            u = torch.as_tensor(self.model.policy.unscale_action(
                actor(o.reshape(-1, o.shape[-1])).numpy()))
            return ((u - self.mean) / self.std).float().reshape(*o.shape[:-1], -1)

        return act


def learn_seed(erd, params, args, seed: int) -> list[float]:
    ev = Evaluator(erd.meta["env"], params, args.obs, [seed], erd.action_mean, erd.action_std)
    task = ev.tasks[0]
    model = _model(_space(erd, args.obs, task.action_low, task.action_high), seed, args.size)
    _fill(model, erd, args.obs, args.size)
    policy = _Policy(model, erd.action_mean, erd.action_std)
    returns = []
    for done in range(args.every, args.steps + 1, args.every):
        model.train(gradient_steps=args.every, batch_size=PAPER["batch"])
        returns.append(float(ev.rollout(policy).summary(0.99, 5.0)[0, 0]))
        print(f"seed {seed} step {done}: return {returns[-1]:.1f}", flush=True)
    return returns


def _space(erd, obs_type: str, low, high):
    """A stand-in env with the ERD's spaces (SB3 needs one to build its networks)."""
    import gymnasium as gym

    o, _ = erd.obs(obs_type)
    lo, hi = (np.broadcast_to(np.asarray(x, np.float32), erd.action_mean.shape) for x in (low, high))

    class Spaces(gym.Env):
        observation_space = gym.spaces.Box(-np.inf, np.inf, (o.shape[1],), np.float32)
        action_space = gym.spaces.Box(lo, hi, dtype=np.float32)

        def reset(self, *, seed=None, options=None):
            return np.zeros(o.shape[1], np.float32), {}

        def step(self, action):
            return np.zeros(o.shape[1], np.float32), 0.0, False, False, {}

    return Spaces()


def _welch(a: np.ndarray, b: np.ndarray) -> tuple[float, float, float]:
    """mean(a) - mean(b) with its 95% Welch t-interval (independent groups)."""
    va, vb = a.var(ddof=1) / len(a), b.var(ddof=1) / len(b)
    df = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))
    half = t_quantile(0.95, max(int(df), 1)) * float(np.sqrt(va + vb))
    d = float(a.mean() - b.mean())
    return d, d - half, d + half


LEVELS = (-500, -400, -300, -200)  # raw return levels (the arm's do-nothing policy: about -585)


def _first(curves: np.ndarray, level: float, every: int) -> str:
    """``metrics.first_reach`` in thousands of steps ("-" if never)."""
    at = first_reach(curves, level, every)
    return "-" if at is None else f"{at / 1000:.1f}"


def _row(name: str, curves: np.ndarray, every: int) -> tuple[str, np.ndarray]:
    m = curve_metrics(curves, every, 1000)
    seeds = [curve_metrics(c, every, 1000) for c in curves]
    rise = interval([s.rise_time / 1000 for s in seeds])
    final = curves[:, -max(1, 1000 // every):].mean(1)  # each seed's last 1,000 steps
    f = interval(final)
    return (f"| {name} | {len(curves)} | {m.rise_time / 1000:.1f} | "
            f"{interval_cell(rise, digits=1)} | {m.settling_time / 1000:.1f} | "
            f"{m.final_return:.2f} | {interval_cell(f, digits=1)} | "
            + " | ".join(_first(curves, v, every) for v in LEVELS) + " |", final)


def summary(sb3: np.ndarray, ours: dict[str, np.ndarray], every: int) -> str:
    lines = [f"Evaluations every {every} learning steps (mlddpg's curves read at the same steps). "
             "tau_rise and tau_s of the seed-mean curve (the paper's Appendix), in thousands of "
             "steps; per-seed tau_rise and the raw return over the last 1,000 steps: mean [95% "
             "t-interval over seeds]; \"first reaches L\": the first step (thousands) at which "
             "the seed-mean curve, averaged over 1,000 steps, reaches raw return L.", "",
             "| learner | seeds | tau_rise | per-seed tau_rise | tau_s | R_f | final raw return | "
             + " | ".join(f"first reaches {v}" for v in LEVELS) + " |",
             "| --- " * (7 + len(LEVELS)) + "|"]
    row, sb3_final = _row("SB3 DDPG", sb3, every)
    lines.append(row)
    diffs = []
    for name, curves in ours.items():
        row, final = _row(name, curves, every)
        lines.append(row)
        d, lo, hi = _welch(sb3_final, final)
        diffs.append(f"- SB3 minus {name}, final raw return: {d:+.1f} [{lo:+.1f}, {hi:+.1f}] "
                     f"(Welch t-interval, n = {len(sb3_final)} and {len(final)})")
    return "\n".join(lines + [""] + diffs) + "\n"


def _ours(run: Path, every: int, steps: int) -> np.ndarray:
    s, _, cols = read_curve(run / "curve.csv")
    pick = [int(np.flatnonzero(s == t)[0]) for t in range(every, steps + 1, every)]
    return cols["return"][:, pick]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("erd", type=Path)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--obs", default="unrelated")
    ap.add_argument("--size", type=int, default=30000)
    ap.add_argument("--seeds", default="0-4")
    ap.add_argument("--steps", type=int, default=40000)
    ap.add_argument("--every", type=int, default=1000)
    ap.add_argument("--params", default="params.yaml")
    ap.add_argument("--ours", nargs="*", default=[], help="[LABEL=]RUN_DIR: mlddpg runs beside it")
    args = ap.parse_args()
    torch.set_num_threads(1)
    lo, hi = (int(x) for x in args.seeds.split("-"))
    erd = load(args.erd)
    params = with_plant(load_params(args.params), erd.meta["env"], erd.meta["env_params"])
    path = args.out / "curves.json"
    done = json.loads(path.read_text()) if path.is_file() else {}
    done.pop("every", None)
    for seed in range(lo, hi + 1):
        if str(seed) not in done:  # a cut-off run resumes at the next unfinished seed
            done[str(seed)] = learn_seed(erd, params, args, seed)
            args.out.mkdir(parents=True, exist_ok=True)
            write_text(path, json.dumps({**done, "every": args.every}, indent=1) + "\n")
            done.pop("every", None)
    sb3 = np.array([done[str(s)] for s in range(lo, hi + 1)])
    named = [str(r).partition("=") if "=" in str(r) else (f"mlddpg {Path(r).name}", "", r)
             for r in args.ours]
    ours = {label: _ours(Path(path), args.every, args.steps) for label, _, path in named}
    text = summary(sb3, ours, args.every)
    write_text(args.out / "summary.md", text)
    steps = np.arange(args.every, args.steps + 1, args.every)
    lines = {"SB3 DDPG": (steps, sb3)} | {k: (steps, v) for k, v in ours.items()}
    mean_curves({f"{erd.meta['env']} o_{args.obs} {args.size // 1000}K, same ERD prefix": lines},
                args.out / "curves.png", columns=1)
    print(text)


if __name__ == "__main__":
    sys.exit(main())
