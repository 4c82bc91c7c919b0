"""dvc.yaml cannot go stale: every stage depends on each module its command can run
(mlddpg/pipeline/deps.py, from the import graph), and the caching stays fine-grained."""

import shutil
from pathlib import Path

from mlddpg.pipeline import deps

ROOT = Path(__file__).resolve().parents[1]


def test_every_stage_depends_on_the_code_it_runs():
    stale = [f"{name}: missing {' '.join(miss)}" for name, miss in deps.missing(ROOT)]
    assert not stale, "\n".join(stale) + "\nregenerate: python -m mlddpg.pipeline.deps --write"


def test_each_command_has_its_own_module():
    mods = deps.command_modules()
    assert mods["train"] == "mlddpg.cli.train" and mods["eval"] == "mlddpg.cli.evaluate"
    assert len(set(mods.values())) >= 6  # collect/export share one; the rest one each


def test_training_does_not_run_the_report_and_pretraining_builds_no_plant():
    """A report change must not rerun training; an ERD and the learning code are all that
    pre-training runs (no simulator, no trainer)."""
    train = deps.required("mlddpg train --algo mlddpg --obs unrelated")
    assert "mlddpg/learn/trainer.py" in train and "mlddpg/build/offline_run.py" in train
    assert not any(f.startswith(("mlddpg/report/", "mlddpg/cli/report.py")) for f in train)
    assert "mlddpg/envs/assets/arm2.xml" not in train  # files only; the folder covers assets
    assert "mlddpg/envs/arm2.py" in train  # reached by name through the plant registry
    pre = deps.required("mlddpg pretrain --obs unrelated")
    assert "mlddpg/learn/pretrain.py" in pre
    assert not any(f.startswith(("mlddpg/envs/", "mlddpg/learn/trainer.py")) for f in pre)
    both = deps.required("mlddpg pretrain --obs state && mlddpg train --obs state")
    assert both == pre | train


def test_a_stage_missing_a_module_fails_and_write_restores_it(tmp_path):
    """Drop one module from one stage: --check names exactly that stage and module; --write
    puts it back and keeps the data deps and everything else."""
    for name in ("dvc.yaml", "params.yaml"):
        shutil.copy(ROOT / name, tmp_path / name)
    (tmp_path / ".dvc").mkdir()
    (tmp_path / ".dvc" / "config").write_text("[core]\n    no_scm = true\n")
    text = (tmp_path / "dvc.yaml").read_text()
    head, sep, rest = text.partition("\n  eval:\n")
    cut = rest.replace("      - mlddpg/evaluate/final.py\n", "", 1)
    assert cut != rest, "the eval stage lists mlddpg/evaluate/final.py"
    (tmp_path / "dvc.yaml").write_text(head + sep + cut)
    stale = deps.missing(tmp_path)
    assert stale and all(n.startswith("eval@") for n, _ in stale)
    assert all(miss == ["mlddpg/evaluate/final.py"] for _, miss in stale)
    assert deps.main(["--root", str(tmp_path), "--check"]) == 1
    assert deps.main(["--root", str(tmp_path), "--write"]) == 0
    assert (tmp_path / "dvc.yaml").read_text() == text
    assert deps.missing(tmp_path) == []


def test_listing_collapses_a_whole_subpackage():
    learn = {deps.module_file(m) for m in deps._graph().modules if m.startswith("mlddpg.learn")}
    assert deps.listing(learn | {"mlddpg/__init__.py"}) == ["mlddpg/__init__.py", "mlddpg/learn"]
    some = {"mlddpg/learn/nets.py", "mlddpg/envs/task.py"}
    assert deps.listing(some) == ["mlddpg/envs", "mlddpg/learn/nets.py"]


def test_every_parameter_a_stage_names_is_in_params_yaml():
    """`dvc repro` refuses a stage whose params entry params.yaml lacks (the tiny pipeline of
    the tests writes every default, so only this check sees params.yaml itself)."""
    import yaml

    params = yaml.safe_load((ROOT / "params.yaml").read_text())
    stages = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]
    missing = set()
    for name, stage in stages.items():
        for key in (k for k in stage.get("params", []) if isinstance(k, str) and "${" not in k):
            node = params
            for part in key.split("."):
                if not isinstance(node, dict) or part not in node:
                    missing.add(f"{name}: {key}")
                    break
                node = node[part]
    assert not missing, sorted(missing)
