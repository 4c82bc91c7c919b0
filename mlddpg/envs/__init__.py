"""Plants and observation models behind one interface (``task.Task``), built by registry name
(``make.py``): the 2-link arm (``arm2.py``) and the octopus arm (``octopus.py``), each with its
MJCF in ``assets/``, any Gymnasium env as a task (``from_gym.py``) and any task as a Gymnasium
env (``as_gym.py``). Importing ``mlddpg.envs`` (or any module in it) registers
``mlddpg/TwoLinkArm-v0`` and ``mlddpg/OctopusArm-v0`` with Gymnasium (``registration.py``), so
``gym.register_envs(mlddpg.envs)`` and ``gym.make("mlddpg.envs:mlddpg/TwoLinkArm-v0")`` work;
``import mlddpg`` alone loads no Gymnasium.

Rendering (``render_mode="rgb_array"``) is headless by default (``registration.py``, imported
first, sets ``MUJOCO_GL``)."""

from mlddpg.envs.registration import register_plants

register_plants()
