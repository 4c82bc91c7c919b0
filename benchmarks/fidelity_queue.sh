#!/usr/bin/env bash
# Run fidelity experiments one after another in a clone of this repository that follows main:
# before each, the clone takes main's latest commit (the experiment's code), then
# benchmarks/fidelity.sh runs it there. Usage: benchmarks/fidelity_queue.sh CLONE NAME ...
# CLONE is created with `git clone` of this repository when missing; it uses this checkout's
# .venv (PYTHONPATH puts the clone's own package first).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
clone=$1; shift
[[ -d $clone/.git ]] || git clone -q "$here" "$clone"
for name in "$@"; do
  git -C "$clone" checkout -q HEAD -- params.yaml dvc.lock
  git -C "$clone" pull -q --ff-only
  (cd "$clone" && env -u OMP_NUM_THREADS PYTHONPATH="$clone" PATH="$here/.venv/bin:$PATH" \
     benchmarks/fidelity.sh "$name")
done
