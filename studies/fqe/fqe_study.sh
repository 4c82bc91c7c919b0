#!/usr/bin/env bash
# The FQE study of docs/results/fqe.md (`make fqe`; not part of `make paper`): runs that keep a
# policy every so many learning steps, then `mlddpg fqe` on each run, checked against the truth
# where the plant runs. Five learner seeds each; FQE at the fqe section's defaults with 20,000
# regression steps and 20 truth rollouts per policy and seed.
#   the arm:        30K OU ERD, o_unrelated and o_redundant, DDPG and ML-DDPG, 40K steps, tau 1e-3
#                   (the paper's), a snapshot every 4,000 steps (10 policies per seed)
#   Reacher-v5:     30K OU ERD, the same two algorithms, 20K steps, a snapshot every 2,000
#   Minari, no env: Reacher's ERD written as a Minari dataset that names no env
#                   (tools/minari_without_env.py), imported, learned from: estimates only
# Every step is skipped when its output exists, and training resumes its checkpoint, so a cut
# run goes on where it stopped. Then studies/fqe/fqe_table.py writes the tables.
# Usage: studies/fqe/fqe_study.sh [OUT]   (default data/fqe-study)
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=${1:-data/fqe-study}
P=(--params params.yaml)
SEEDS=0-4
export MINARI_DATASETS_PATH=$PWD/$OUT/minari
mkdir -p "$OUT/minari"

collect() { [[ -f $2 ]] || mlddpg collect --env "$1" --size 30000 --out "$2" "${P[@]}"; }
pretrain() { [[ -f $4 ]] || mlddpg pretrain --data "$1" --obs "$2" --size 30000 --seeds $SEEDS \
  --steps "$3" --out "$4" "${P[@]}"; }
train() {  # OUT ALGO DATA OBS STEPS SNAPSHOT MODEL|-
  local model=(); [[ $7 != - ]] && model=(--model "$7")
  [[ -f $1/run.json ]] || mlddpg train --algo "$2" --data "$3" --obs "$4" --size 30000 --seeds $SEEDS \
    --steps "$5" --tau 0.001 --eval-interval "$6" --snapshot-interval "$6" "${model[@]}" \
    --out "$1" --resume "${P[@]}"
}
fqe() { [[ -f $2/fqe.json ]] || mlddpg fqe "$1" --out "$2" --steps 20000 --truth-episodes 20 "${P[@]}"; }

study() {  # NAME ENV ERD STEPS SNAPSHOT OBS...
  local name=$1 env=$2 erd=$3 steps=$4 snap=$5; shift 5
  [[ $env == - ]] || collect "$env" "$erd"
  for obs in "$@"; do
    local m=$OUT/models/$name-$obs.pt
    pretrain "$erd" "$obs" 5000 "$m"
    for algo in ddpg mlddpg; do
      local model=-; [[ $algo == mlddpg ]] && model=$m
      train "$OUT/runs/$name-$obs-$algo" $algo "$erd" "$obs" "$steps" "$snap" "$model"
      fqe "$OUT/runs/$name-$obs-$algo" "$OUT/fqe/$name-$obs-$algo"
    done
  done
}

study arm2 arm2 "$OUT/arm2.npz" 40000 4000 unrelated
study reacher Reacher-v5 "$OUT/reacher.npz" 20000 2000 unrelated
if [[ ! -f $OUT/reacher-noenv.npz ]]; then
  [[ -d $MINARI_DATASETS_PATH/mlddpg/reacher-noenv-v0 ]] || \
    python tools/minari_without_env.py "$OUT/reacher.npz" mlddpg/reacher-noenv-v0
  mlddpg collect --minari mlddpg/reacher-noenv-v0 --out "$OUT/reacher-noenv.npz" "${P[@]}"
fi
study reacher-noenv - "$OUT/reacher-noenv.npz" 20000 2000 unrelated
study arm2 arm2 "$OUT/arm2.npz" 40000 4000 redundant
python studies/fqe/fqe_table.py "$OUT/fqe" docs/results/fqe
