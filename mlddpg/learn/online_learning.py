"""Online ML-DDPG: learning while collecting (the paper's future work), and offline-to-online.

Each seed k has its own environment and its own data, in the ERD's layout (every observation
type, the raw action, reward, internal states, episode boundaries), so a run's data is an ERD
that `mlddpg pretrain` and `train` read. Every learning step takes one environment step per
seed with the actor's action plus OU exploration noise in the actuator's units, appends the
transition to that seed's data, and then learns from a mini-batch of it.

Determinism and exact resume: every random draw comes from the seed's named streams
("online-task", "online-noise/<obs>", "online-ou"). The environment's state is not pickled: a
checkpoint keeps each seed's streams as they were when its current episode started, and a
resume replays that episode's stored actions, which rebuilds the simulator, the reference
schedule and the observation histories bit for bit.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from mlddpg.common.seeding import torch_generator
from mlddpg.data.erd import save as save_erd
from mlddpg.data.online_data import Collector, SeedData
from mlddpg.data.replay import Batch, uniform_indices
from mlddpg.learn import pretrain
from mlddpg.learn.engine import Engine, wrap
from mlddpg.learn.objectives import trainable
from mlddpg.learn.optim import Adam


class OnlineSource:
    """The trainer's data source when learning while collecting (``learn.trainer.Source``).

    Before learning step t every seed's environment takes one step with its greedy action plus
    the exploration noise, and the transition joins that seed's data; the mini-batch then comes
    from the data so far. ML-DDPG (``model`` given): the model network keeps learning on the
    growing data, ``model_steps`` updates of its loss per learning step, and every
    ``model_sync`` steps its layer 1 (weights, bias, batch norm) is copied into actor, critic
    and both targets, which keep it frozen until the next copy.

    Without a ``collector`` the data stays as given: offline learning on each seed's own data
    (``mlddpg train --replay``, an online run's final data); ML-DDPG's layer 1 then stays the
    one pre-trained on it.

    The model's update is ``learn.pretrain.model_step`` with ``learn.optim.Adam``, run on the
    run's engine (``set_engine``: compiled as one graph like the learning step, or eager); the
    pre-training before the first learning step runs eagerly (the engine is not chosen yet).
    """

    def __init__(self, data: SeedData, collector: Collector | None, obs_type: str, mean, std,
                 model=None, pretrain_cfg=None, model_steps: int = 1, model_sync: int = 1000):
        self.data, self.collector, self.obs_type = data, collector, obs_type
        self.action_mean, self.action_std = np.asarray(mean, float), np.asarray(std, float)
        # the data so far, (K, n, dim), a view (appends write beyond it): shapes and batch norm
        self.obs = torch.from_numpy(data.arrays[f"obs_{obs_type}"][:, :data.n])
        self.model, self.cfg = model, pretrain_cfg
        self.model_steps, self.model_sync = model_steps, model_sync
        self.opt = Adam(trainable(model), pretrain_cfg.lr) if model else None
        self.objective = pretrain.objective(pretrain_cfg.objective) if model else None
        self._model_step = wrap(Engine(False, 1), pretrain, "model_step")
        self.model_gens = [torch_generator(s, "online-model-batches") for s in data.seeds]

    def action_dim(self) -> int:
        return self.data.arrays["action"].shape[2]

    def sample(self, gens, batch_size: int) -> Batch:
        idx = uniform_indices(self.data.n, gens, batch_size).numpy()
        return self.data.batch(idx, self.obs_type, self.action_mean, self.action_std)

    def set_engine(self, engine: Engine) -> None:
        """Run the model's updates during the run on the trainer's engine."""
        self._model_step = wrap(engine, pretrain, "model_step")

    def fit_model(self, steps: int, first: int = 1) -> None:
        """``steps`` updates of the model's loss on the data so far (the pre-training, and the
        updates during the run)."""
        self.model.train()
        for i in range(steps):
            batch = self.sample(self.model_gens, self.cfg.batch_size)
            vals = self._model_step(self.model, self.opt, batch, self.cfg, self.objective)
            pretrain.check_finite(vals[:, 0], self.data.seeds, first + i)

    def layer1(self) -> dict[str, torch.Tensor]:
        """The model's layer 1, for make_learner (its initial copy)."""
        return {k: v.detach().clone() for k, v in self.model.state.state_dict().items()}

    @torch.no_grad()
    def sync(self, learner) -> None:
        state = self.model.state.state_dict()
        for net in learner.modules().values():
            net.state.load_state_dict(state)

    def advance(self, learner, step: int) -> None:
        if self.collector is None:
            return
        o = torch.from_numpy(self.collector.current(self.obs_type)).unsqueeze(1)
        a = learner.actor.greedy()(o).numpy().reshape(len(self.data.seeds), -1)
        self.collector.step(a, self.action_mean, self.action_std)
        if self.model is not None:
            self.fit_model(self.model_steps, step * self.model_steps + 1)
            if (step + 1) % self.model_sync == 0:
                self.sync(learner)

    def save(self, out) -> None:
        """Each seed's collected data as an ERD in the run folder (``data-s<seed>.npz``, what
        pretrain and train read); a replay's data stay where they are."""
        if self.collector is not None:
            for k, seed in enumerate(self.data.seeds):
                save_erd(self.data.erd(k), Path(out) / f"data-s{seed}.npz")

    def state(self) -> dict:
        if self.collector is None:   # a replay's data and model do not change
            return {}
        out = {"data": self.data.state(), "collector": self.collector.state(),
               "model_gens": [g.get_state() for g in self.model_gens]}
        if self.model is not None:
            out |= {"model": self.model.state_dict(), "model_opt": self.opt.state()}
        return out

    def load_state(self, state: dict) -> None:
        if self.collector is None:
            return
        self.data.load_state(state["data"])
        self.collector.load_state(state["collector"])
        for g, s in zip(self.model_gens, state["model_gens"]):
            g.set_state(s)
        if self.model is not None:
            self.model.load_state_dict(state["model"])
            self.opt.load_state(state["model_opt"])
