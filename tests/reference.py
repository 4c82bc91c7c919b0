"""Plain-autograd reference steps that the tests of the learning step share."""

from mlddpg.learn import ddpg


def actor_and_targets(lr, opt, batch, cfg):
    """DDPG's actor update by plain autograd and ``opt`` (a torch.optim.Adam over the actor's
    trainable parameters), with the updated critic, then both soft target updates; the actor's
    per-seed loss before the update."""
    aloss = ddpg.actor_loss(lr.actor, lr.critic, batch.obs, cfg.saturation_weight, cfg.saturation_bound)
    opt.zero_grad()
    aloss.sum().backward()
    opt.step()
    ddpg.soft_update(lr.actor_target, lr.actor, cfg.tau)
    ddpg.soft_update(lr.critic_target, lr.critic, cfg.tau)
    return aloss.detach()
