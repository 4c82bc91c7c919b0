#!/bin/bash
# Online learning on the other plants at their offline protocol's sizes (docs/results/online.md):
# the octopus (3 seeds, 30,000 learning steps) and Gymnasium's Pendulum-v1 (3 seeds, 20,000),
# DDPG and ML-DDPG on o_unrelated, each followed by offline learning on its own data (--replay);
# then one report over them. The arm's online runs are dvc.yaml's online stages (make paper).
#
#   benchmarks/online_plants.sh [OUT]        # default data/online-plants; PARAMS=... to change
#
# An interrupted run continues where it stopped (--resume); every run is seeded.
set -euo pipefail
OUT=${1:-data/online-plants}
PARAMS=${PARAMS:-docs/results/params.yaml}   # the paper protocol's params (tau 1e-3, M = 5,000)
M=${MLDDPG:-.venv/bin/mlddpg}

plant() {  # name env seeds steps
  for algo in ddpg mlddpg; do
    "$M" train --online --env "$2" --obs unrelated --algo "$algo" --seeds "$3" --steps "$4" \
      --params "$PARAMS" --resume --out "$OUT/runs/$1-unrelated-$algo"
    "$M" train --replay "$OUT/runs/$1-unrelated-$algo" --algo "$algo" --steps "$4" \
      --params "$PARAMS" --resume --out "$OUT/replay/$1-unrelated-$algo"
  done
}

plant octopus octopus 0-2 30000
plant pendulum Pendulum-v1 0-2 20000
"$M" report --runs "$OUT/runs,$OUT/replay" --out "$OUT/report" --no-probe --params "$PARAMS"
