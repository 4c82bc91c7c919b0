"""Learning, with no simulator: networks, Adam, the DDPG losses and learning step, the engine,
THE training loop, pre-training and the layer-1 objectives, where layer 1 comes from, online
data, and policy.pt.

import-linter keeps mujoco, gymnasium, rerun, matplotlib and numba out of this package
(pyproject.toml, ``[tool.importlinter]``)."""
