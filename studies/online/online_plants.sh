#!/bin/bash
# Online learning on the other plants at their offline protocol's sizes (docs/results/online.md):
# the octopus (3 seeds, 30,000 learning steps, the paper protocol's params) and Gymnasium's
# Pendulum-v1 (5 seeds, 20,000 steps, docs/results/gym.md's params: tau 1e-2), DDPG and
# ML-DDPG on o_unrelated, each followed by offline learning on its own data (--replay); then
# one report over them. The arm's online runs are dvc.yaml's online stages (make paper).
#
#   studies/online/online_plants.sh [OUT] [PLANT...]   # default data/online-plants, both plants
#
# An interrupted run continues where it stopped (--resume); every run is seeded.
set -euo pipefail
OUT=${1:-data/online-plants}
shift || true
PLANTS=${*:-octopus pendulum}
M=${MLDDPG:-.venv/bin/mlddpg}

plant() {  # name env seeds steps params
  for algo in ddpg mlddpg; do
    "$M" train --online --env "$2" --obs unrelated --algo "$algo" --seeds "$3" --steps "$4" \
      --params "$5" --resume --out "$OUT/runs/$1-unrelated-$algo"
    "$M" train --replay "$OUT/runs/$1-unrelated-$algo" --algo "$algo" --steps "$4" \
      --params "$5" --resume --out "$OUT/replay/$1-unrelated-$algo"
  done
}

for name in $PLANTS; do
  case $name in
    octopus) plant octopus octopus 0-2 30000 docs/results/params.yaml ;;
    pendulum) plant pendulum Pendulum-v1 0-4 20000 docs/results/gym/params.yaml ;;
    *) echo "unknown plant $name (octopus | pendulum)" >&2; exit 2 ;;
  esac
done
# one report over both plants (its final window: the last 1,000 learning steps)
"$M" report --runs "$OUT/runs,$OUT/replay" --out "$OUT/report" --no-probe --params docs/results/params.yaml
