#!/usr/bin/env bash
# ML-DDPG against DDPG on Gymnasium envs (the paper's open question "how it performs on other
# benchmarks"): 30K ERD, 5 seeds, 20K learning steps, M = 5,000 pre-training steps as in the
# paper's protocol, both observation types; tau = 1e-2 (at the paper's 1e-3 neither algorithm
# moves Pendulum-v1 off its zero-action return within 20K steps: DDPG's final return was about
# -1,290 against -1,306). Usage: studies/gym/gym_study.sh OUT [ENV ...]
set -euo pipefail
out=${1:?usage: gym_study.sh OUT [ENV ...]}; shift
envs=("${@:-Pendulum-v1 Reacher-v5}"); envs=(${envs[@]})
mkdir -p "$out"
cat > "$out/params.yaml" <<YAML
pretrain: {steps: 5000}
train: {steps: 20000, tau: 0.01, eval_workers: 0}
YAML
P=(--params "$out/params.yaml")
for env in "${envs[@]}"; do
  name=${env//\//--}  # file-safe as mlddpg names it
  erd="$out/erd/$name.npz"
  [ -f "$erd" ] || mlddpg collect --env "$env" --size 30000 --out "$erd" "${P[@]}"
  for obs in unrelated redundant; do
    model="$out/models/$name-$obs.pt"
    [ -f "$model" ] || mlddpg pretrain --data "$erd" --obs "$obs" --size 30000 --seeds 0-4 --out "$model" "${P[@]}"
    for algo in ddpg mlddpg; do
      run="$out/runs/$name-$obs-$algo"
      [ -f "$run/run.json" ] || mlddpg train --algo "$algo" --data "$erd" --obs "$obs" --size 30000 \
        --seeds 0-4 --model "$model" --out "$run" --force "${P[@]}"
    done
  done
done
mlddpg report --runs "$out/runs" --out "$out/report" "${P[@]}"
