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


def _tmp_pipeline(tmp_path, edit=None):
    for name in ("dvc.yaml", "params.yaml"):
        shutil.copy(ROOT / name, tmp_path / name)
    (tmp_path / ".dvc").mkdir()
    (tmp_path / ".dvc" / "config").write_text("[core]\n    no_scm = true\n")
    text = (tmp_path / "dvc.yaml").read_text()
    if edit is not None:
        (tmp_path / "dvc.yaml").write_text(edit(text))
    return text


def _fails_then_restored(tmp_path, text: str, found, stage: str, expected: list[str]) -> None:
    """``found`` (deps.missing or deps.missing_params) names exactly ``stage``'s variants and
    ``expected``; --check fails; --write puts dvc.yaml back byte for byte."""
    stale = found(tmp_path)
    assert stale and all(n.startswith(f"{stage}@") for n, _ in stale)
    assert all(miss == expected for _, miss in stale)
    assert deps.main(["--root", str(tmp_path), "--check"]) == 1
    assert deps.main(["--root", str(tmp_path), "--write"]) == 0
    assert (tmp_path / "dvc.yaml").read_text() == text
    assert found(tmp_path) == []


def test_a_stage_missing_a_module_fails_and_write_restores_it(tmp_path):
    """Drop one module from one stage: --check names exactly that stage and module; --write
    puts it back and keeps the data deps and everything else."""
    def cut(text):
        head, sep, rest = text.partition("\n  eval:\n")
        assert "      - mlddpg/evaluate/final.py\n" in rest, "the eval stage lists mlddpg/evaluate/final.py"
        return head + sep + rest.replace("      - mlddpg/evaluate/final.py\n", "", 1)

    text = _tmp_pipeline(tmp_path, cut)
    _fails_then_restored(tmp_path, text, deps.missing, "eval", ["mlddpg/evaluate/final.py"])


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


def test_a_stage_missing_a_param_its_command_reads_fails_and_write_restores_it(tmp_path):
    """Drop train.tau from the grid's DDPG stage: --check names exactly that stage's variants
    and that key; --write lists it again and changes nothing else."""
    def cut(text):
        head, sep, rest = text.partition("\n  ddpg:\n")
        block, nxt, tail = rest.partition("\n  mlddpg:\n")
        assert block.count("      - train.tau\n") == 1, "the ddpg stage lists train.tau"
        return head + sep + block.replace("      - train.tau\n", "", 1) + nxt + tail

    text = _tmp_pipeline(tmp_path, cut)
    _fails_then_restored(tmp_path, text, deps.missing_params, "ddpg", ["train.tau"])


def test_what_a_command_reads_and_what_its_flags_set():
    """The cache may not lie about the learner, the layer-1 mode or the objective: a call
    reads each unless its command line sets it."""
    from mlddpg.build.command_params import reads

    grid = "mlddpg train --algo ddpg --learner ddpg --layer1-mode frozen --obs unrelated --size 15000"
    r = reads(grid.split())
    assert not r & {"train.learner", "train.layer1_mode", "train.obs", "train.size", "pretrain.objective",
                    "td3.policy_delay", "td3bc.alpha", "train.model"}
    assert {"train.tau", "train.steps", "network.hidden", "train.data", "train.out"} <= r
    bare = reads("mlddpg train --algo ddpg".split())
    assert {"train.learner", "train.layer1_mode", "pretrain.objective", "td3.policy_delay",
            "td3bc.alpha", "train.aux_weight", "pretrain.lr"} <= bare
    td3 = reads("mlddpg train --algo mlddpg --learner td3 --layer1-mode frozen".split())
    assert {"td3.policy_delay", "pretrain.objective", "train.model"} <= td3 and "td3bc.alpha" not in td3
    model = reads("mlddpg train --algo mlddpg --model m.pt --layer1-mode frozen".split())
    assert not model & {"pretrain.objective", "train.model"}
    assert "pretrain.objective" in reads("mlddpg pretrain --obs unrelated".split())
    assert "pretrain.objective" not in reads("mlddpg pretrain --objective reward".split())
    online = reads("mlddpg train --online --env arm2 --algo mlddpg".split())
    assert {"online.warmup", "online.model_sync", "pretrain.steps"} <= online
    assert "collect.env" not in online and "collect.env" in reads("mlddpg train --online".split())
    assert reads("mlddpg report --runs a --out b".split()) >= {"train.saturation_bound", "report.seed"}


def test_the_grid_stages_pin_the_papers_learner_and_mode_and_list_the_objective():
    import yaml

    stages = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]
    for name in ("ddpg", "mlddpg", "octopus-ddpg", "octopus-mlddpg"):
        assert "--learner ddpg --layer1-mode frozen" in stages[name]["cmd"], name
    assert "pretrain.objective" in stages["pretrain"]["params"]
    # the grid's ML-DDPG names its --model: the objective is the model's, a data dependency
    assert "--model" in stages["mlddpg"]["cmd"] and "pretrain.objective" not in stages["mlddpg"]["params"]


def test_every_flag_that_sets_a_param_is_known():
    """``command_params.FLAGS`` against the CLI: every option whose help names a params default
    is in the table, and the value the help shows is the table key's value."""
    import click
    import typer

    from mlddpg.build.command_params import FLAGS
    from mlddpg.cli import app
    from mlddpg.config.params import Params

    group = typer.main.get_command(app)
    ctx = click.Context(group)
    p = Params()
    for command, table in FLAGS.items():
        cmd = group.get_command(ctx, command)
        named = {o for prm in cmd.params if isinstance(prm, click.Option) and "(default" in (prm.help or "")
                 for o in prm.opts + prm.secondary_opts if o != "--params"}
        assert named <= set(table), (command, named - set(table))
        for prm in cmd.params:
            if isinstance(prm, click.Option) and prm.opts[0] in table and "(default " in (prm.help or ""):
                section, _, key = table[prm.opts[0]].partition(".")
                obj = getattr(p, section)
                if not hasattr(obj, key):
                    obj = getattr(p, f"{section}_defaults")
                assert f"(default {getattr(obj, key)}," in prm.help, (command, prm.opts, prm.help)
