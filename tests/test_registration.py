"""The plants' Gymnasium ids registered the Gymnasium way: importing ``mlddpg.envs`` registers
them, ``gym.register_envs(mlddpg.envs)`` says so explicitly, ``gym.make("mlddpg.envs:ID")``
needs no import before it, registering again warns of nothing, and ``import mlddpg`` alone
loads no Gymnasium. Each form runs in a fresh interpreter (warnings as errors), since this
test session has registered the ids already."""

import subprocess
import sys

import pytest

IDS = ("mlddpg/TwoLinkArm-v0", "mlddpg/OctopusArm-v0")


def _run(code: str) -> str:
    out = subprocess.run([sys.executable, "-W", "error", "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out.stdout.strip()


FORMS = {
    "import mlddpg.envs": "import mlddpg.envs, gymnasium as gym\n",
    "gym.register_envs": "import gymnasium as gym\nimport mlddpg.envs\ngym.register_envs(mlddpg.envs)\n",
}


@pytest.mark.parametrize("form", FORMS)
def test_importing_the_envs_package_registers_both_plants(form):
    code = FORMS[form] + (f"for i in {IDS!r}:\n"
                          "    env = gym.make(i)\n"
                          "    print(env.spec.id, env.observation_space.shape[0])\n")
    assert _run(code).splitlines() == ["mlddpg/TwoLinkArm-v0 18", "mlddpg/OctopusArm-v0 192"]


@pytest.mark.parametrize("gym_id", IDS)
def test_module_colon_id_needs_no_import_before_it(gym_id):
    code = ("import sys, gymnasium as gym\n"
            f"assert {gym_id!r} not in gym.registry and 'mlddpg.envs' not in sys.modules\n"
            f"env = gym.make('mlddpg.envs:{gym_id}')\n"
            "print(env.spec.id, type(env.unwrapped).__module__)")
    plant = "arm2" if "TwoLink" in gym_id else "octopus"
    assert _run(code) == f"{gym_id} mlddpg.envs.{plant}"


def test_registering_again_changes_nothing_and_warns_of_nothing():
    code = ("import importlib, gymnasium as gym, mlddpg.envs\n"
            f"before = [gym.registry[i] for i in {IDS!r}]\n"
            "importlib.reload(mlddpg.envs)\n"
            "from mlddpg.envs.registration import register_plants\n"
            "print(register_plants())\n"
            f"assert [gym.registry[i] for i in {IDS!r}] == before\n"
            "import mlddpg.envs.make, mlddpg.envs.arm2\n"
            "gym.make('mlddpg/TwoLinkArm-v0')")
    assert _run(code) == "[]"


def test_the_top_level_package_registers_nothing_and_loads_no_gymnasium():
    code = ("import sys, mlddpg\n"
            "print('gymnasium' in sys.modules, [m for m in sys.modules if m.startswith('mlddpg.envs')])")
    assert _run(code) == "False []"


def test_the_arm_renders_rgb_frames_headless():
    import os

    import gymnasium as gym
    import numpy as np
    import pytest

    import mlddpg.envs  # noqa: F401

    if not os.environ.get("DISPLAY"):
        assert os.environ.get("MUJOCO_GL") == "egl"
    env = gym.make("mlddpg/TwoLinkArm-v0", render_mode="rgb_array")
    env.reset(seed=0)
    try:
        first = env.render()
    except Exception as exc:   # a machine without an OpenGL backend: say which
        pytest.skip(f"no MuJoCo rendering backend here ({type(exc).__name__}: {exc})")
    assert first.shape == (480, 480, 3) and first.dtype == np.uint8 and first.max() > 0
    for _ in range(20):
        env.step(np.full(2, 5.0, dtype=np.float32))
    assert np.abs(env.render().astype(int) - first).sum() > 0   # the arm moved
    env.close()
    plain = gym.make("mlddpg/TwoLinkArm-v0")
    plain.reset(seed=0)
    assert plain.render() is None
    from mlddpg.envs.arm2 import TwoLinkArm

    with pytest.raises(ValueError, match="renders rgb_array"):
        TwoLinkArm(render_mode="depth_array")
