"""Terminal transitions (terminal = 1) in the critic's update, for DDPG and ML-DDPG.

The critic's target (docs/method.md#critic): y = r + gamma (1 - terminal) Q'(o', pi'(o'));
where the episode terminated
the target is the reward alone, whatever o' is. The arm's ERDs never terminate, so the batches
and terminal flags here are synthetic.
"""

import copy
import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest
import torch

from mlddpg.common.seeding import torch_generator
from mlddpg.config.params import Params
from mlddpg.data.replay import Transitions
from mlddpg.learn import ddpg, pretrain
from mlddpg.learn.nets import frozen_stats

P = Params()
NET, CFG = P.network, P.train
OBS, ACT, B = 18, 2, 32
SEEDS = (0, 1)
BIG_Q = 50.0  # the targets' Q' is about this, so a bootstrap that is not cut shows clearly


def _terminal(k: int, b: int) -> torch.Tensor:
    """A different terminal pattern per seed, about a third of the rows."""
    t = torch.zeros(k, b)
    for i in range(k):
        t[i, i::3] = 1.0
    return t


def _synthetic(k: int = len(SEEDS), b: int = B, seed: int = 0) -> tuple[Transitions, torch.Tensor]:
    """k * b synthetic transitions and the (k, b) index that batches row i * b + j as row j of
    seed i (mini-batches come from Transitions.batch, whatever type it returns)."""
    g = torch_generator(seed, "test-terminals")
    n = k * b
    tr = Transitions(obs=torch.randn(n, OBS, generator=g), action=torch.randn(n, ACT, generator=g),
                     reward=-torch.rand(n, generator=g) * 2, next_obs=torch.randn(n, OBS, generator=g),
                     terminal=_terminal(k, b).reshape(n), action_mean=np.zeros(ACT),
                     action_std=np.ones(ACT))
    return tr, torch.arange(n).reshape(k, b)


@pytest.fixture(scope="module", params=["ddpg", "mlddpg"])
def algo(request):
    return request.param


@pytest.fixture(scope="module")
def layer1(arm_erd):
    return pretrain.random_layer1_weights(arm_erd, "unrelated", SEEDS, NET)


def _learner(algo, layer1):
    lr = ddpg.make_learner(OBS, ACT, SEEDS, NET, CFG, layer1 if algo == "mlddpg" else None)
    with torch.no_grad():
        lr.critic_target.out.bias.fill_(BIG_Q)
    return lr


def _hand_target(lr, batch, gamma):
    """y by hand: r where terminal, r + gamma Q'(o', pi'(o')) elsewhere (targets in eval mode)."""
    o, a, r, o2, terminal = batch
    with torch.no_grad():
        q2 = lr.critic_target(o2, lr.actor_target(o2))
    return torch.where(terminal.bool(), r, r + gamma * q2)


def _hand_loss(lr, batch, gamma, l2):
    """mean_B (y - Q(o, a))^2 + (lambda_c / 2) sum ||W||^2 over the critic's trained weights."""
    o, a = batch[0], batch[1]
    y = _hand_target(lr, batch, gamma)
    with torch.no_grad(), frozen_stats(lr.critic):
        q = lr.critic(o, a)
        penalty = sum(w.square().sum((1, 2)) for w in lr.critic.weights())
    return (y - q).square().mean(-1) + 0.5 * l2 * penalty


def test_critic_loss_cuts_the_bootstrap_where_terminal(algo, layer1):
    lr = _learner(algo, layer1)
    tr, idx = _synthetic()
    batch = tr.batch(idx)
    o, a, r, o2, terminal = batch
    assert 0 < terminal.sum() < terminal.numel()
    y = _hand_target(lr, batch, CFG.gamma)
    assert torch.equal(y[terminal.bool()], r[terminal.bool()])          # y = r exactly there
    assert (y - r)[~terminal.bool()].min() > 0.9 * CFG.gamma * BIG_Q      # bootstrapped elsewhere
    for l2 in (0.0, CFG.critic_l2):
        loss = ddpg.critic_loss(lr.critic, lr.critic_target, lr.actor_target, batch, CFG.gamma, l2)
        assert loss.shape == (len(SEEDS),)
        torch.testing.assert_close(loss, _hand_loss(lr, batch, CFG.gamma, l2))
    # o' of a terminal row does not enter the loss at all; o' of any other row does
    loss = ddpg.critic_loss(lr.critic, lr.critic_target, lr.actor_target, batch, CFG.gamma, 0.0)
    end = tr.terminal.bool().unsqueeze(-1)
    for moved, changes in ((end, False), (~end, True)):
        shifted = dataclasses.replace(tr, next_obs=torch.where(moved, tr.next_obs + 100.0, tr.next_obs))
        other = ddpg.critic_loss(lr.critic, lr.critic_target, lr.actor_target, shifted.batch(idx),
                                 CFG.gamma, 0.0)
        if changes:
            assert (other - loss).abs().min() > 1e-3
        else:
            torch.testing.assert_close(other, loss, rtol=1e-6, atol=0.0)


def test_all_terminal_batch_ignores_the_targets(algo, layer1):
    """With every row terminal the loss is mean (r - Q(o, a))^2: the targets play no part."""
    lr = _learner(algo, layer1)
    tr, idx = _synthetic(seed=1)
    tr = dataclasses.replace(tr, terminal=torch.ones_like(tr.terminal))
    o, a, r = tr.batch(idx)[:3]
    loss = ddpg.critic_loss(lr.critic, lr.critic_target, lr.actor_target, tr.batch(idx), CFG.gamma, 0.0)
    with torch.no_grad(), frozen_stats(lr.critic):
        want = (r - lr.critic(o, a)).square().mean(-1)
    torch.testing.assert_close(loss, want)
    with torch.no_grad():
        lr.critic_target.out.bias.fill_(-1e4)
    torch.testing.assert_close(ddpg.critic_loss(lr.critic, lr.critic_target, lr.actor_target,
                                                tr.batch(idx), CFG.gamma, 0.0), want)


def _learning_step(lr, tr: Transitions):
    """ddpg.learning_step on a uniform mini-batch of ``tr``: (closs, aloss) and that batch."""
    batch = tr.batch(tr.indices(lr.gens, CFG.batch_size))
    return ddpg.learning_step(lr, batch, CFG), batch


def _with_terminals(arm_erd) -> Transitions:
    """The arm's transitions with every third one marked terminal."""
    tr = Transitions.from_erd(arm_erd, "unrelated")
    terminal = torch.zeros(len(tr))
    terminal[::3] = 1.0
    return dataclasses.replace(tr, terminal=terminal)


def _networks(lr):
    """A copy of the networks the critic loss reads (the learner's change in the update)."""
    return SimpleNamespace(critic=copy.deepcopy(lr.critic), critic_target=copy.deepcopy(lr.critic_target),
                           actor_target=copy.deepcopy(lr.actor_target))


def test_learning_step_critic_loss_with_terminals(algo, layer1, arm_erd):
    """The critic loss learning_step reports is the explicit formula on the mini-batch it
    learned from, terminals cut, for the networks as they were before the update."""
    tr = _with_terminals(arm_erd)
    lr = _learner(algo, layer1)
    for _ in range(3):
        before = _networks(lr)
        (closs, aloss), batch = _learning_step(lr, tr)
        terminal = batch[4]
        assert terminal.shape == (len(SEEDS), CFG.batch_size)
        assert 0 < terminal.sum() < terminal.numel()
        want = _hand_loss(before, batch, CFG.gamma, CFG.critic_l2)
        torch.testing.assert_close(closs, want, rtol=1e-5, atol=1e-5)
        # the same batch with the bootstrap not cut would have given a clearly different loss
        uncut = _hand_loss(before, tuple(batch[:4]) + (torch.zeros_like(terminal),), CFG.gamma,
                           CFG.critic_l2)
        assert (uncut - closs).abs().min() > 1.0
        assert torch.isfinite(aloss).all()
