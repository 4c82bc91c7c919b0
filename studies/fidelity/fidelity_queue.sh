#!/usr/bin/env bash
# Run fidelity experiments one after another in a clone of this repository: before each, the
# clone checks out the latest commit of this repository's branch REF (default: the branch
# `fidelity` where it exists, else main), then studies/fidelity/fidelity.sh runs the experiment there.
# Usage: [REF=branch] studies/fidelity/fidelity_queue.sh CLONE NAME ...
# CLONE is created with `git clone` of this repository when missing; it uses this checkout's
# .venv (PYTHONPATH puts the clone's own package first).
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
clone=$1; shift
[[ -d $clone/.git ]] || git clone -q "$here" "$clone"
ref=${REF:-$(git -C "$here" rev-parse -q --verify fidelity >/dev/null && echo fidelity || echo main)}
for name in "$@"; do
  git -C "$clone" checkout -q HEAD -- params.yaml dvc.lock
  git -C "$clone" fetch -q origin "$ref"
  git -C "$clone" checkout -q --detach FETCH_HEAD
  (cd "$clone" && PYTHONPATH="$clone" PATH="$here/.venv/bin:$PATH" \
     studies/fidelity/fidelity.sh "$name")
done
