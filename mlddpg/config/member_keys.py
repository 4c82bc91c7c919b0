"""The hyperparameters a member of a batched run has its own value of (``config.members``), by
member key: the params section and field each sets. Searched inside one batch by `mlddpg tune`
(``config.tuning``)."""

VALUES = {"actor_lr": ("train", "actor_lr"), "critic_lr": ("train", "critic_lr"),
          "tau": ("train", "tau"), "critic_l2": ("train", "critic_l2"),
          "saturation_weight": ("train", "saturation_weight"),
          "td3_target_noise": ("td3", "target_noise"), "td3_noise_clip": ("td3", "noise_clip"),
          "td3bc_alpha": ("td3bc", "alpha")}

# params key -> member key
MEMBER_KEYS = {f"{section}.{name}": key for key, (section, name) in VALUES.items()}
