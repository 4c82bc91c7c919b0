"""Greedy rollouts on the evaluation reference, batched over seeds (PAPER.md section 4).

Every evaluation of a run replays the same episode: the evaluation reference is fixed and the
observation noise of o_unrelated is drawn from a stream that restarts at each evaluation, so a
learning curve measures changes of the policy only.
"""

from __future__ import annotations

import dataclasses
import json
import pickle
import queue
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from mlddpg.config import NetworkConfig, Params, build
from mlddpg.envs import make_batch, make_task
from mlddpg.errors import DataError
from mlddpg.nets import Actor, Critic
from mlddpg.seeding import numpy_rng

POLICY_FORMAT = "mlddpg-policy"
CURVE_COLUMNS = ("return", "saturation_share", "final_distance", "mean_q", "discounted_return")


@dataclass
class Rollout:
    """One episode per seed; arrays are (K, T, ...) and ``valid`` masks steps after the end."""

    obs: np.ndarray
    action: np.ndarray      # scaled, as the actor produced it
    control: np.ndarray     # applied to the plant (unscaled and clipped)
    reward: np.ndarray
    state: np.ndarray       # s_t before each action, plus the final one: (K, T + 1, s)
    distance: np.ndarray    # tip/target distance after each action
    valid: np.ndarray
    q: np.ndarray           # critic's Q(o_t, a_t) along the rollout
    features: np.ndarray | None = None  # learned state s = layer 1 (o_t): (K, T, hidden)
    terminated: np.ndarray | None = None  # (K,) the episode ended on the task's own terms
    warmup: int = 0                        # the first steps were random actions, not the policy
    q_end: np.ndarray | None = None        # (K,) Q(o_n, pi(o_n)) after a time-limit cut, else 0

    def lengths(self) -> np.ndarray:
        return self.valid.sum(axis=1)

    def summary(self, gamma: float, bound: float) -> np.ndarray:
        """(K, 5) rows of CURVE_COLUMNS over the policy's steps (after any warm-up).

        The realised discounted return-to-go of an episode cut by the time limit is bootstrapped
        with the critic's Q(o_n, pi(o_n)), as the critic's own target is: without it every late
        state would look overestimated by the missing tail.
        """
        out = np.zeros((len(self.reward), len(CURVE_COLUMNS)))
        w = self.warmup
        for k, (r, v) in enumerate(zip(self.reward, self.valid)):
            n = int(v.sum())
            if n <= w:  # the episode ended during the warm-up: the policy never acted
                out[k] = np.nan
                continue
            g = 0.0 if self.q_end is None else float(self.q_end[k])
            togo = np.zeros(n)
            for t in range(n - 1, -1, -1):  # discounted return-to-go from every visited state
                g = r[t] + gamma * g
                togo[t] = g
            out[k] = (r[w:n].sum(), float((np.abs(self.action[k, w:n]) > bound).mean()),
                      self.distance[k, n - 1], self.q[k, w:n].mean(), togo[w:].mean())
        return out


class Evaluator:
    """Rolls out K policies at once on K copies of the task (``reference='eval'``).

    With ``warmup`` > 0 (the octopus generalisation test of PAPER.md section 7) the first
    ``warmup`` actions are uniform random activations from the stream "eval-warmup", then the
    policy acts for the task's usual episode length.
    """

    def __init__(self, env: str, params: Params, obs_type: str, seeds: Sequence[int],
                 action_mean: np.ndarray, action_std: np.ndarray, reference: str = "eval",
                 warmup: int = 0):
        self.seeds, self.warmup = list(seeds), warmup
        self.batch = make_batch(env, params, obs_type, len(self.seeds), reference)
        for task in self.tasks:
            task.episode_steps += warmup
        self.mean = np.asarray(action_mean, dtype=np.float64)
        self.std = np.asarray(action_std, dtype=np.float64)

    @property
    def tasks(self) -> list:
        return self.batch.tasks

    @property
    def obs_dim(self) -> int:
        return self.batch.builders[0].dim

    @torch.no_grad()
    def rollout(self, actor: Actor, critic: Critic | None = None, features: bool = False) -> Rollout:
        was_training = actor.training
        actor.eval()
        k, tasks = len(self.seeds), self.tasks
        t_max, p = tasks[0].episode_steps, tasks[0].action_dim
        lo, hi = tasks[0].action_low, tasks[0].action_high
        obs = np.zeros((k, t_max, self.obs_dim), np.float32)
        act = np.zeros((k, t_max, p), np.float32)
        ctrl = np.zeros((k, t_max, p))
        rew, dist = np.zeros((k, t_max)), np.zeros((k, t_max))
        state = np.zeros((k, t_max + 1, tasks[0].state_dim))
        valid = np.zeros((k, t_max), bool)
        current = np.zeros((k, self.obs_dim), np.float32)
        ended = np.zeros(k, bool)
        warm = [numpy_rng(seed, "eval-warmup") for seed in self.seeds]
        current[:], state[:, 0] = self.batch.reset([numpy_rng(s, "eval-noise") for s in self.seeds])
        policy, current_t = actor.greedy(), torch.from_numpy(current).unsqueeze(1)  # a view
        alive = np.arange(k)
        for t in range(t_max):
            obs[:, t] = current
            if t < self.warmup:
                u = np.stack([g.uniform(lo, hi, p) for g in warm])
                a = ((u - self.mean) / self.std).astype(np.float32)
            else:
                a = policy(current_t).numpy()[:, 0]
                u = np.clip(self.mean + self.std * a, lo, hi)
            act[:, t] = a
            ctrl[:, t] = u
            o, r, d, s, terminated, truncated = self.batch.step(u, alive)
            rows = alive if len(alive) < k else slice(None)  # basic indexing while all run
            current[rows], rew[rows, t], dist[rows, t], state[rows, t + 1] = o, r, d, s
            valid[rows, t] = True
            over = terminated | truncated
            ended[alive[over]] = terminated[over]
            alive = alive[~over]
            if not len(alive):
                break
        q, q_end = np.zeros((k, t_max)), np.zeros(k)
        if critic is not None:
            critic_training = critic.training
            critic.eval()
            q = critic(torch.from_numpy(obs), torch.from_numpy(act)).numpy().astype(np.float64)
            last = torch.from_numpy(current).unsqueeze(1)  # o_n, the observation after the last step
            q_end = critic(last, policy(last)).squeeze(1).numpy().astype(np.float64) * ~ended
            critic.train(critic_training)
        feats = actor.state(torch.from_numpy(obs)).numpy() if features else None
        actor.train(was_training)
        return Rollout(obs, act, ctrl, rew, state, dist, valid, q, feats, ended, self.warmup, q_end)


def zero_action_return(env: str, params: Params) -> float:
    """Undiscounted return of u = 0 on the evaluation reference: the do-nothing baseline."""
    task = make_task(env, params, "eval")
    task.reset(numpy_rng(0, "eval-noise"))
    total, done = 0.0, False
    while not done:
        r, terminated, truncated = task.step(np.zeros(task.action_dim))
        total, done = total + r, terminated or truncated
    return total


@dataclass
class Policy:
    """A trained run's final actor and critic (all its seeds) and what they were trained on."""

    spec: dict
    params: Params          # the run's params with the plant exactly as it was trained on
    actor: Actor
    critic: Critic
    action_mean: np.ndarray
    action_std: np.ndarray

    @property
    def seeds(self) -> list[int]:
        return list(self.spec["seeds"])

    def evaluator(self) -> Evaluator:
        return Evaluator(self.spec["env"], self.params, self.spec["obs_type"], self.seeds,
                         self.action_mean, self.action_std)


def load_policy(run_dir: str | Path, params: Params) -> Policy:
    """Read ``RUN_DIR/policy.pt``; one DataError line for a missing or foreign file."""
    path = Path(run_dir) / "policy.pt"
    if not path.is_file():
        raise DataError(f"{path}: no final policy (finish `mlddpg train` for this run first)")
    try:
        blob = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # truncated or foreign file
        raise DataError(f"{path}: unreadable policy file: {str(exc).splitlines()[0][:200]}") from None
    if not isinstance(blob, dict) or blob.get("format") != POLICY_FORMAT:
        raise DataError(f"{path}: not an mlddpg policy file")
    spec, env = blob["spec"], blob["spec"]["env"]
    net = build(NetworkConfig, spec["network"], "policy.network")
    env_cfg = build(type(params.env(env)), blob["env_params"], f"policy.{env}")
    k = len(spec["seeds"])
    gens = [torch.Generator().manual_seed(0) for _ in range(k)]  # overwritten by the weights
    args = (k, blob["obs_dim"], blob["action_dim"], net.hidden, gens, net.batch_norm, net.bn_momentum)
    actor, critic = Actor(*args), Critic(*args)
    actor.load_state_dict(blob["actor"])
    critic.load_state_dict(blob["critic"])
    return Policy(spec, dataclasses.replace(params, **{env: env_cfg}), actor.eval(), critic.eval(),
                  np.asarray(blob["action_mean"]), np.asarray(blob["action_std"]))


def episode_numbers(roll: Rollout, seeds: Sequence[int], gamma: float, bound: float) -> list[dict]:
    """Per-seed numbers of one evaluation episode (the eval JSON)."""
    out = []
    lengths = roll.lengths()
    for k, row in enumerate(roll.summary(gamma, bound)):
        n = int(lengths[k])
        w = roll.warmup
        cells = {c: (None if np.isnan(v) else float(v)) for c, v in zip(CURVE_COLUMNS, row)}
        out.append({"seed": int(seeds[k]), "steps": n, **cells,
                    "terminated": bool(roll.terminated[k]) if roll.terminated is not None else False,
                    "ended_in_warmup": n <= w,
                    "policy_return": float(roll.reward[k, w:n].sum()),
                    "mean_distance": float(roll.distance[k, :n].mean()),
                    "max_abs_action": float(np.abs(roll.action[k, w:n]).max()) if n > w else 0.0})
    return out


def evaluate_run(run_dir: str | Path, params: Params, out: str | Path | None = None,
                 rrd: str | Path | None = None, record: bool = True) -> dict:
    """`mlddpg eval`: roll out every seed's final policy once on the evaluation reference;
    write ``eval.json`` and the Fig. 4 PNG into ``out`` (default the run folder) and the
    Rerun recording to ``rrd`` (default ``out/eval.rrd``). Returns the JSON content."""
    from mlddpg import recording
    from mlddpg.atomic import write_text
    from mlddpg.report import fig4

    run_dir = Path(run_dir)
    out = Path(out) if out is not None else run_dir
    policy = load_policy(run_dir, params)
    spec, tr = policy.spec, policy.spec["train"]
    evaluator = policy.evaluator()
    roll = evaluator.rollout(policy.actor, policy.critic, features=True)
    name = f"{spec['env']} o_{spec['obs_type']} {spec['size'] // 1000}K {spec['algo']}"
    result = {"run": str(run_dir), "env": spec["env"], "algo": spec["algo"], "obs_type": spec["obs_type"],
              "size": spec["size"], "steps": tr["steps"],
              "zero_action_return": zero_action_return(spec["env"], policy.params),
              "seeds": episode_numbers(roll, policy.seeds, tr["gamma"], tr["saturation_bound"])}
    result["mean_return"] = float(np.mean([s["return"] for s in result["seeds"]]))
    episodes = [("", roll)]
    warmup = getattr(policy.params.env(spec["env"]), "random_actions", 0)
    if warmup:  # the generalisation test: random excitation first, then the policy
        gen = Evaluator(spec["env"], policy.params, spec["obs_type"], policy.seeds, policy.action_mean,
                        policy.action_std, warmup=warmup).rollout(policy.actor, policy.critic, features=True)
        result["generalisation"] = {
            "random_actions": warmup,
            "seeds": episode_numbers(gen, policy.seeds, tr["gamma"], tr["saturation_bound"])}
        episodes.append(("generalisation/", gen))
    if record:
        rrd = Path(rrd) if rrd is not None else out / "eval.rrd"
        recording.write(rrd, episodes, evaluator.tasks[0], policy.seeds, tr["saturation_bound"],
                        recording_id=f"mlddpg-eval-{run_dir.name}")
        result["recording"] = str(rrd)
    fig4(roll, evaluator.tasks[0], policy.seeds, f"Fig. 4: {name}", out / "fig4.png")
    write_text(out / "eval.json", json.dumps(result, indent=2) + "\n")
    return result


def _compact(module: torch.nn.Module) -> torch.nn.Module:
    """A copy that owns just its own tensors (the fused engine's parameters are views into one
    flat buffer per network, which pickle would write out once per view)."""
    import copy

    out = copy.deepcopy(module)
    for p in out.parameters():
        p.data = p.data.clone()
    for sub in out.modules():
        for name, b in sub._buffers.items():
            if b is not None:
                sub._buffers[name] = b.clone()
    return out


def _evaluation_worker(jobs, done, args: tuple, threads: int) -> None:
    """Child process of a CurveEvaluator: one Evaluator, snapshots in, summaries out."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the trainer handles Ctrl-C and closes us
    torch.set_num_threads(threads)
    torch.set_flush_denormal(True)
    *evaluator_args, gamma, bound = args
    evaluator = Evaluator(*evaluator_args)
    while True:
        msg = jobs.get()
        if msg is None:
            return
        step, actor, critic = pickle.loads(msg)
        try:
            out = pickle.dumps((step, evaluator.rollout(actor, critic).summary(gamma, bound), None))
        except Exception as exc:  # hand it to the trainer, which raises it; never hang
            try:
                out = pickle.dumps((step, None, exc))
            except Exception:  # an exception that does not pickle: its message then
                out = pickle.dumps((step, None, RuntimeError(f"{type(exc).__name__}: {exc}")))
        done.put(out)  # pickled here, so the queue's feeder thread cannot fail on it


class CurveEvaluator:
    """The learning curve's evaluations (every ``eval_interval`` learning steps).

    ``workers`` = 0: each evaluation runs inline, in the trainer. ``workers`` = 1: a worker
    process on the other core evaluates the snapshots handed to it, one after another, with up
    to ``depth`` waiting; while that many wait, the trainer evaluates the next one itself. So
    the worker never idles while there is work, and the trainer takes the excess when
    evaluating costs more than training between two evaluations.

    Snapshots are pickled at ``submit`` time, so the worker evaluates exactly the policy of that
    step; both paths run the same single-threaded rollout, so the curve is the same bit for bit
    whoever evaluated which step, and ``results`` hands them back in step order.
    """

    depth = 2

    def __init__(self, env: str, params: Params, obs_type: str, seeds: Sequence[int],
                 action_mean: np.ndarray, action_std: np.ndarray, gamma: float, bound: float,
                 workers: int = 0, threads: int = 1):
        self.gamma, self.bound = gamma, bound
        self.done: list[tuple[int, np.ndarray]] = []
        self.waiting: list[int] = []  # steps handed to the worker, oldest first
        self.here = self.sent = 0     # evaluations the trainer ran itself / handed over
        self.proc = None
        self.inline = Evaluator(env, params, obs_type, seeds, action_mean, action_std)
        if workers == 0:
            return
        import multiprocessing as mp

        ctx = mp.get_context("spawn")
        # Queues write from a feeder thread: handing over a snapshot never blocks training.
        self.jobs, self.finished = ctx.Queue(), ctx.Queue()
        args = (env, params, obs_type, list(seeds), np.asarray(action_mean), np.asarray(action_std),
                gamma, bound)
        self.proc = ctx.Process(target=_evaluation_worker,
                                args=(self.jobs, self.finished, args, threads), daemon=True)
        self.proc.start()

    def _evaluate_here(self, step: int, actor: Actor, critic: Critic) -> None:
        threads = torch.get_num_threads()
        if threads != 1:  # the worker's rollout is single-threaded: keep the numbers identical
            torch.set_num_threads(1)
        try:
            self.done.append((step, self.inline.rollout(actor, critic).summary(self.gamma, self.bound)))
        finally:
            if threads != 1:
                torch.set_num_threads(threads)
        self.here += 1

    def submit(self, step: int, actor: Actor, critic: Critic) -> None:
        if self.proc is not None:
            self._poll()
            if len(self.waiting) < self.depth:  # the worker takes it
                self.jobs.put(pickle.dumps((step, _compact(actor), _compact(critic))))
                self.waiting.append(step)
                self.sent += 1
                return
        self._evaluate_here(step, actor, critic)

    def _receive(self, block: bool) -> bool:
        while True:
            try:
                msg = self.finished.get(timeout=1.0) if block else self.finished.get_nowait()
                break
            except queue.Empty:
                if not self.proc.is_alive():
                    raise RuntimeError("the evaluation worker died") from None
                if not block:
                    return False
        step, summary, error = pickle.loads(msg)
        self.waiting.remove(step)
        if error is not None:
            raise error
        self.done.append((step, summary))
        return True

    def _poll(self) -> None:
        while self.waiting and self._receive(block=False):
            pass

    def results(self, wait: bool = False) -> list[tuple[int, np.ndarray]]:
        """Finished (step, summary) pairs since the last call, in step order, up to the oldest
        evaluation still running in the worker; ``wait`` for all of them."""
        if self.proc is not None:
            while wait and self.waiting:
                self._receive(block=True)
            self._poll()
        limit = self.waiting[0] if self.waiting else None
        ready = sorted((d for d in self.done if limit is None or d[0] < limit), key=lambda d: d[0])
        self.done = [d for d in self.done if limit is not None and d[0] >= limit]
        return ready

    def close(self) -> None:
        if self.proc is not None:
            if self.proc.is_alive():
                self.jobs.put(None)
                self.proc.join(timeout=10)
            if self.proc.is_alive():
                self.proc.kill()
                self.proc.join()
            for q in (self.jobs, self.finished):
                q.cancel_join_thread()  # never wait on a feeder thread for a dead reader
                q.close()
            self.proc = None
