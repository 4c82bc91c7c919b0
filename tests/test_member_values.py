"""Each member's own hyperparameters in the learning step (mlddpg/learn/member_values.py): a
member's numbers do not depend on its batch mates' values, a member's values act on it alone,
and a batch whose members differ computes, member by member, what a batch of numbers computes
(eager and compiled); compiled, changing a member's value never recompiles the step."""

import dataclasses

import pytest
import torch

from mlddpg.config.learners import TD3BCConfig, TD3Config
from mlddpg.config.params import Params
from mlddpg.learn import ddpg, engine, td3
from mlddpg.learn.member_values import MemberValues, member_values, uniform

P = Params()
SEEDS = (0, 1)
B = dataclasses.replace(P.train, actor_lr=3e-4, critic_lr=2e-3, tau=0.01, critic_l2=0.01,
                        saturation_weight=10.0)


@pytest.fixture(scope="module")
def tr(terminal_tr):
    return terminal_tr


def _train(tr, values: MemberValues | None, cfg=P.train, steps=5, make=ddpg.make_learner,
           step=None):
    lr = make(18, 2, SEEDS, P.network, cfg, None, None, values)
    step = step or (lambda lr, batch: ddpg.learning_step(lr, batch, cfg))
    gens = [torch.Generator().manual_seed(s) for s in SEEDS]
    for _ in range(steps):
        step(lr, tr.batch(tr.indices(gens, 64)))
    return lr


def _member(lr, k: int) -> list[torch.Tensor]:
    return [t[k] for m in lr.modules().values() for t in m.state_dict().values() if t.dim() > 0]


def test_alike_members_are_numbers_and_differing_ones_tensors():
    same = member_values([(P.train, TD3Config(), TD3BCConfig())] * 3)
    assert same == uniform(3, P.train) and not isinstance(same.tau, torch.Tensor) and same.tau == P.train.tau
    mixed = member_values([(P.train, TD3Config(), TD3BCConfig()), (B, TD3Config(noise_clip=0.3),
                                                                   TD3BCConfig(alpha=5.0))])
    assert all(isinstance(v, torch.Tensor) for v in mixed)
    assert mixed.actor_lr.dtype == torch.float64 and mixed.tau.dtype == torch.float32
    assert mixed.tau.tolist() == pytest.approx([P.train.tau, 0.01])
    assert mixed.noise_clip.tolist() == pytest.approx([0.5, 0.3]) and mixed.alpha.tolist() == [2.5, 5.0]


def test_a_member_learns_what_it_learns_beside_any_batch_mate(tr):
    """Member 1 with values B beside a default member 0 ends bit-identical to member 1 of a
    batch where both take B (as numbers); member 0 ends as in an all-default batch."""
    mixed = member_values([(P.train, TD3Config(), TD3BCConfig()), (B, TD3Config(), TD3BCConfig())])
    both = _train(tr, mixed)
    all_b = _train(tr, None, cfg=B)
    defaults = _train(tr, None)
    for a, b in zip(_member(both, 1), _member(all_b, 1), strict=True):
        assert torch.equal(a, b)
    for a, b in zip(_member(both, 0), _member(defaults, 0), strict=True):
        assert torch.equal(a, b)
    assert not all(torch.equal(a, b) for a, b in zip(_member(both, 1), _member(defaults, 1)))


def test_td3bc_members_take_their_own_noise_clip_and_alpha(tr):
    """TD3+BC: member 1's own target-noise clip and alpha, beside a default member 0, give what
    a batch of numbers with member 1's values gives it."""
    own = (P.train, TD3Config(target_noise=0.1, noise_clip=0.2), TD3BCConfig(alpha=7.0))
    mixed = member_values([(P.train, TD3Config(), TD3BCConfig()), own])

    def stepper(lr, batch):
        noise = td3.target_noise(lr, tuple(batch.action.shape[1:]), lr.values.target_noise)
        return td3.learning_step(lr, batch, noise, P.train, True, True)
    both = _train(tr, mixed, make=td3.make_twin_learner, step=stepper)
    alone = _train(tr, member_values([own] * 2), make=td3.make_twin_learner, step=stepper)
    for a, b in zip(_member(both, 1), _member(alone, 1), strict=True):
        assert torch.equal(a, b)


@pytest.mark.slow
def test_changing_a_member_s_value_does_not_recompile(tr):
    import torch._dynamo.utils as dynamo_utils

    mixed = member_values([(P.train, TD3Config(), TD3BCConfig()), (B, TD3Config(), TD3BCConfig())])
    lr = ddpg.make_learner(18, 2, SEEDS, P.network, P.train, None, None, mixed)
    step = engine.step_function(engine.Engine(compiled=True, threads=1))
    gens = [torch.Generator().manual_seed(s) for s in SEEDS]
    step(lr, tr.batch(tr.indices(gens, 64)), P.train)
    frames = dynamo_utils.counters["stats"]["unique_graphs"]
    lr.values.tau.copy_(torch.tensor([0.02, 0.03]))
    lr.values.actor_lr.copy_(torch.tensor([1e-3, 2e-3], dtype=torch.float64))
    before = [t.clone() for t in lr.actor_target.parameters()]
    step(lr, tr.batch(tr.indices(gens, 64)), P.train)
    assert dynamo_utils.counters["stats"]["unique_graphs"] == frames
    assert not all(torch.equal(a, b) for a, b in zip(before, lr.actor_target.parameters()))


def test_compiled_a_member_among_tensors_learns_what_it_learns_among_numbers(tr):
    """Compiled too, member 0 (default values) beside a member with values B (so every value a
    (K,) tensor) ends bit-identical to member 0 of a batch of defaults (numbers)."""
    def compiled(values):
        step = engine.step_function(engine.Engine(compiled=True, threads=1))
        return _train(tr, values, step=lambda lr, batch: step(lr, batch, P.train))

    mixed = compiled(member_values([(P.train, TD3Config(), TD3BCConfig()), (B, TD3Config(), TD3BCConfig())]))
    numbers = compiled(None)
    for a, b in zip(_member(mixed, 0), _member(numbers, 0), strict=True):
        assert torch.equal(a, b)
