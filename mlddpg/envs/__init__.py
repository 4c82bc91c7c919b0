"""Plants and observation models behind one interface (``task.Task``), built by registry name
(``make.py``): the 2-link arm (``arm2.py``) and the octopus arm (``octopus.py``), each with its
MJCF in ``assets/``, any Gymnasium env as a task (``from_gym.py``) and any task as a Gymnasium
env (``as_gym.py``). Importing ``mlddpg.envs.make`` registers ``mlddpg/TwoLinkArm-v0`` and
``mlddpg/OctopusArm-v0`` with Gymnasium."""
