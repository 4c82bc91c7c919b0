# The README's two commands: `make repro` (the main job) and `make test`.
# Both create .venv when it is missing or stale (pyproject.toml changed, python gone).
SHELL := /bin/bash
.SHELLFLAGS := -o pipefail -c
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
HASH   := $(shell sha256sum pyproject.toml | cut -c1-16)
# One stamp per install: the pipeline's extra for `make repro`, the dev tools for `make test`.
STAMP  := $(VENV)/.installed-dev-$(HASH)
PIPELINE_STAMP := $(VENV)/.installed-pipeline-$(HASH)
export DVC_NO_ANALYTICS := 1
export DVC_SITE_CACHE_DIR ?= $(CURDIR)/.dvc/site-cache
export PIP_DISABLE_PIP_VERSION_CHECK := 1
export NO_MKDOCS_2_WARNING := 1
export PATH := $(CURDIR)/$(VENV)/bin:$(PATH)

# The paper's protocol (its Sec. IV, docs/method.md): every [quick] value of params.yaml back to the paper.
# Written once, in mlddpg/config/protocol.py (from the config's defaults); expanded when a recipe
# runs, after its $(STAMP) prerequisite has installed the package.
PAPER_SET = $(shell $(PY) -m mlddpg.config.protocol)

.PHONY: install repro paper paper-set modern fidelity fqe test docs bench bench-sb3-env bench-d3rlpy-env clean-venv

install: $(STAMP)

# [dev] (the test tools, Ray, the docs) for `make test` and the studies.
$(STAMP): pyproject.toml
	@if ! $(PY) -c "import sys" >/dev/null 2>&1; then rm -rf $(VENV) && $(PYTHON) -m venv $(VENV); fi
	$(PY) -m pip install -q -e ".[dev]"
	@rm -f $(VENV)/.installed-dev-* $(VENV)/.installed-pipeline-*
	@touch $@ $(PIPELINE_STAMP)

# [pipeline] (the package and DVC) for `make repro`; a [dev] install already holds it.
$(PIPELINE_STAMP): pyproject.toml
	@if ! $(PY) -c "import sys" >/dev/null 2>&1; then rm -rf $(VENV) && $(PYTHON) -m venv $(VENV); fi
	$(PY) -m pip install -q -e ".[pipeline]"
	@rm -f $(VENV)/.installed-pipeline-*
	@touch $@

# The whole pipeline on params.yaml (the quick default); cached stages are skipped.
repro: $(PIPELINE_STAMP)
	dvc repro

# The paper's protocol as a DVC experiment. dvc exp run writes its values into params.yaml and
# dvc.lock; both go back to the quick default afterwards (also after a failure or Ctrl-C), so
# the next `make repro` stays quick. The experiment keeps the paper's values (`dvc exp show`);
# the run's own params.yaml and dvc.lock are kept as data/.paper-params.yaml and
# data/.paper-dvc.lock (tools/publish_results.sh copies them into docs/results).
paper: $(STAMP)
	@mkdir -p data
	@cp params.yaml data/.params.quick.yaml && cp dvc.lock data/.dvc.lock.quick
	@trap 'cp params.yaml data/.paper-params.yaml; cp dvc.lock data/.paper-dvc.lock; \
	  cp data/.params.quick.yaml params.yaml; cp data/.dvc.lock.quick dvc.lock' EXIT; \
	  dvc exp run $(PAPER_SET) 2>&1 | $(PY) tools/stage_times.py --stamp data/paper-run.log
	$(PY) tools/stage_times.py --table data/paper-run.log

# The -S values of the paper's protocol (studies/fidelity/fidelity.sh reads them from here).
paper-set: $(STAMP)
	@echo "$(PAPER_SET)"

# The learners study of docs/results/modern.md (params study, dvc.yaml study-*; not part of `make
# paper`): DDPG, TD3 and TD3+BC x {end to end, the predictive layer frozen, the reward layer frozen,
# the predictive objective auxiliary} on the arm's 30K prefix of the paper's 90K ERD, both
# observation types, 5 seeds, 40K steps, tau 1e-3; and the three cells without another objective
# on Reacher-v5 (30K ERD, o_unrelated, 20K steps). A DVC experiment of its own ("modern"):
# params.yaml and dvc.lock go back to the quick default afterwards, as with `make paper`; the
# run's are kept as data/.modern-params.yaml and data/.modern-dvc.lock.
MODERN_CELLS := {name:end-to-end,algo:ddpg,objective:predictive,mode:frozen,model:''},\
	{name:predictive,algo:mlddpg,objective:predictive,mode:frozen,model:''},\
	{name:reward,algo:mlddpg,objective:reward,mode:frozen,model:-reward},\
	{name:predictive-aux,algo:ddpg,objective:predictive,mode:auxiliary,model:''}
MODERN_SET := -S 'grid.size=[30000]' -S grid.seeds=0-4 -S collect.size=90000 \
	-S pretrain.steps=5000 -S train.steps=40000 -S train.tau=0.001 -S train.eval_workers=1 \
	-S 'representation.objectives=[reward]' -S 'representation.obs=[unrelated,redundant]' \
	-S 'study.learners=[ddpg,td3,td3bc]' -S 'study.obs=[unrelated,redundant]' \
	-S "study.cells=[$(MODERN_CELLS)]" \
	-S 'tasks=[{name:reacher,env:Reacher-v5,size:30000,seeds:0-4,steps:20000}]'

modern: $(STAMP)
	@mkdir -p data
	@cp params.yaml data/.params.quick.yaml && cp dvc.lock data/.dvc.lock.quick
	@trap 'cp params.yaml data/.modern-params.yaml; cp dvc.lock data/.modern-dvc.lock; \
	  cp data/.params.quick.yaml params.yaml; cp data/.dvc.lock.quick dvc.lock' EXIT; \
	  dvc exp run -f -n modern $(MODERN_SET) study-report 2>&1 \
	  | $(PY) tools/stage_times.py --stamp data/modern-run.log
	$(PY) tools/stage_times.py --table data/modern-run.log

# The fidelity experiments of docs/results/fidelity.md (DVC experiments on the paper's protocol).
fidelity: $(STAMP)
	studies/fidelity/fidelity.sh

# The FQE study of docs/results/fqe.md (fitted Q evaluation against the truth; about 45 minutes
# here, not part of `make paper`): outputs in data/fqe-study, tables in docs/results/fqe.
fqe: $(STAMP)
	PATH="$(CURDIR)/$(VENV)/bin:$$PATH" studies/fqe/fqe_study.sh

test: $(STAMP)
	$(VENV)/bin/ruff check mlddpg tests benchmarks studies tools
	$(VENV)/bin/lint-imports
	$(VENV)/bin/mkdocs build --strict --site-dir $(CURDIR)/.site-check && rm -rf .site-check
	$(PY) -m pytest -q -n 2 --dist loadgroup --durations=15

# The documentation site (mkdocs.yml, the pages in docs/) into site/; broken links fail.
# docs/cli.md, the command line reference, is generated from the typer app first
# (mlddpg/cli/reference.py; tests/test_cli_reference.py fails when it is out of date).
docs: $(STAMP)
	$(PY) -m mlddpg.cli.reference --write docs/cli.md
	$(VENV)/bin/mkdocs build --strict

bench: $(STAMP) bench-sb3-env bench-d3rlpy-env
	$(PY) -m benchmarks.speed

clean-venv:
	rm -rf $(VENV)

# Stable-Baselines3 for the learning benchmark, in its own venv (not a project dependency).
# d3rlpy (its FQE, for `python -m benchmarks.speed fqe`) pins gymnasium 1.0.0: a venv of its own, torch pinned
bench-d3rlpy-env: .venv-d3rlpy/bin/python
.venv-d3rlpy/bin/python:
	$(PYTHON) -m venv .venv-d3rlpy
	.venv-d3rlpy/bin/pip install -q torch==2.13.0 d3rlpy==2.8.1

bench-sb3-env: .venv-sb3/bin/python
.venv-sb3/bin/python:
	$(PYTHON) -m venv .venv-sb3
	.venv-sb3/bin/pip install -q torch==2.13.0 stable-baselines3==2.9.2 gymnasium==1.4.0
	.venv-sb3/bin/pip install -q -e .   # benchmarks.speed online: SB3 on mlddpg/TwoLinkArm-v0
