"""Members of a batched run (mlddpg/config/members.py): a members file read and checked as
params.yaml is, each error naming the member and the key."""

import pytest

from mlddpg.common.errors import ConfigError
from mlddpg.config.members import Member, load_members, parse_members, settings, within
from mlddpg.config.params import Params

P = Params()


def test_a_members_file_gives_each_member_its_values_on_the_params(tmp_path):
    f = tmp_path / "members.yaml"
    f.write_text("- {seed: 0}\n- {seed: 1, actor_lr: 3.0e-4, tau: 0.005}\n"
                 "- {seed: 2, size: 15000, td3bc_alpha: 5, td3_noise_clip: 0.3}\n")
    members = load_members(f, P)
    assert members == (Member(0), Member(1, actor_lr=3e-4, tau=0.005),
                       Member(2, size=15000, td3bc_alpha=5.0, td3_noise_clip=0.3))
    train, td3, td3bc = settings(members[1], P)
    assert (train.actor_lr, train.tau, train.critic_lr) == (3e-4, 0.005, P.train.critic_lr)
    assert settings(members[0], P) == (P.train, P.td3, P.td3bc)
    _, td3, td3bc = settings(members[2], P)
    assert (td3.noise_clip, td3.target_noise, td3bc.alpha) == (0.3, P.td3.target_noise, 5.0)
    within(members, 15000)
    with pytest.raises(ConfigError, match=r"members\[2\]\.size 15000 is larger than the ERD \(9000"):
        within(members, 9000)


@pytest.mark.parametrize("raw, message", [
    ([{"seed": 0, "actor_lrr": 1e-3}], r"unknown key m\[0\]\.actor_lrr \(known: "),
    ([{"seed": 0}, {"seed": 1, "policy_delay": 3}],
     r"m\[1\]\.policy_delay: td3\.policy_delay is shared by every member"),
    ([{"seed": 0, "hidden": 50}], r"m\[0\]\.hidden: network\.hidden is shared"),
    ([{"seed": 0, "learner": "td3"}], r"m\[0\]\.learner: train\.learner is shared"),
    ([{"seed": 0, "actor_lr": "fast"}], r"m\[0\]\.actor_lr must be a number"),
    ([{"seed": 0, "tau": 1.5}], r"m\[0\]\.tau must be in \[0, 1\]"),
    ([{"seed": 0, "critic_lr": -1.0}], r"m\[0\]\.critic_lr must be > 0"),
    ([{"seed": 0, "td3bc_alpha": 0}], r"m\[0\]\.td3bc_alpha must be > 0"),
    ([{"seed": -1}], r"m\[0\]\.seed must be >= 0"),
    ([{"seed": 0, "size": 0}], r"m\[0\]\.size must be > 0"),
    ([{"actor_lr": 1e-3}], r"m\[0\]: .*seed"),
    ([3], r"m\[0\] must be a mapping"),
    ({"seed": 0}, r"m must be a non-empty YAML list"),
    ([], r"m must be a non-empty YAML list"),
])
def test_bad_members_are_refused_with_the_member_and_key(raw, message):
    with pytest.raises(ConfigError, match=message):
        parse_members(raw, P, "m")


def test_a_missing_or_broken_members_file_is_one_line(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        load_members(tmp_path / "none.yaml", P)
    (tmp_path / "bad.yaml").write_text("- {seed: 0\n")
    with pytest.raises(ConfigError, match="is not valid YAML"):
        load_members(tmp_path / "bad.yaml", P)
