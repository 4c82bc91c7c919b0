#!/usr/bin/env bash
# The fidelity experiments of docs/results/fidelity.md: each change alone, on the paper's
# protocol (`make paper`'s -S values), as one DVC experiment each. Arm: 30K ERD, o_unrelated,
# 5 seeds, 40K learning steps, tau 1e-3, both algorithms. Octopus: ML-DDPG on both observation
# types (its DDPG and the defaults' ML-DDPG come from `make paper`).
# After each experiment its run and evaluation folders are copied to data/fidelity/NAME/, which
# `studies/fidelity/fidelity_table.py` summarises. Usage: studies/fidelity/fidelity.sh [NAME ...]
set -euo pipefail
cd "$(dirname "$0")/../.."
export DVC_NO_ANALYTICS=1
# the paper's -S values from the config (as `make paper-set` prints them), without make: a clone
# of fidelity_queue.sh has no .venv of its own and runs on this checkout's (PATH)
PY=.venv/bin/python; [[ -x $PY ]] || PY=python
PAPER_SET=$("$PY" -m mlddpg.config.protocol)
OUT=data/fidelity
ARM=(ddpg@arm2-unrelated-30000 mlddpg@arm2-unrelated-30000
     eval@arm2-unrelated-30000-ddpg eval@arm2-unrelated-30000-mlddpg)
OCTO=(octopus-mlddpg@octopus-unrelated-90000 octopus-mlddpg@octopus-redundant-90000
      octopus-eval@octopus-unrelated-90000-mlddpg octopus-eval@octopus-redundant-90000-mlddpg)
# The learner ablations (abl-*): the arm's 30K prefix, both observation types, both algorithms,
# 10 seeds (evaluations in the trainer's process, so two experiments can share the machine).
ABL=(ddpg@arm2-unrelated-30000 mlddpg@arm2-unrelated-30000
     ddpg@arm2-redundant-30000 mlddpg@arm2-redundant-30000
     eval@arm2-unrelated-30000-ddpg eval@arm2-unrelated-30000-mlddpg
     eval@arm2-redundant-30000-ddpg eval@arm2-redundant-30000-mlddpg)
ABL_SET="-S grid.seeds=0-9 -S train.eval_workers=0"
# Independent ERDs (erd-s*): the ERD's own seed, o_unrelated, the three prefixes, 5 seeds each.
# ERD_SIZES=30000 runs the 30K prefix alone (the ML-DDPG minus DDPG comparison without the trend).
ERDS=()
for n in ${ERD_SIZES:-15000 30000 90000}; do ERDS+=("ddpg@arm2-unrelated-$n" "mlddpg@arm2-unrelated-$n"); done
# The decisive comparison (dec-*, docs/method.md "Endpoints"): 10 seeds, evaluations in the
# trainer's process. ML-DDPG as published and (a) the paper's DDPG on the six ERD-0 settings of
# one observation type (dec-erd0-OBS) or on 30K o_unrelated of ERD 1 or 2 (dec-erdN); (b) DDPG
# with the ERD's fixed input standardisation on the same settings (the -fixed experiments).
DEC_SET="-S grid.seeds=0-9 -S train.eval_workers=0"
dec_targets() {  # dec_targets ALGOS OBS SIZES: the train and eval stages of those cells
  local a o n
  for a in $1; do for o in $2; do for n in $3; do
    DEC+=("$a@arm2-$o-$n" "eval@arm2-$o-$n-$a")
  done; done; done
}
# The octopus's controls (octo-abl-*): both algorithms, both observation types, 3 seeds.
OCTO_BOTH=("${OCTO[@]}" octopus-ddpg@octopus-unrelated-90000 octopus-ddpg@octopus-redundant-90000
           octopus-eval@octopus-unrelated-90000-ddpg octopus-eval@octopus-redundant-90000-ddpg)

declare -A CHANGE=(
  [arm-before]="-S arm2.gear=[15.0,7.5] -S arm2.ou.std_fraction=0.32733"  # sigma 0.3: std 0.327
  [arm-defaults]=""
  [arm-damping]="-S arm2.damping=[5.0,2.5]"     # a voltage-driven motor's back-EMF, zeta ~0.7
  [arm-dt]="-S arm2.control_dt=0.04"            # 25 Hz instead of 50 Hz
  [arm-bn]="-S network.bn_init=data"            # batch-norm statistics from the ERD
  [octo-pretrain]="-S pretrain.steps=20000"     # 4x longer pre-training
  [octo-target-gradient]="-S pretrain.target_gradient=true"
  [abl-defaults]=""                                         # today's learner, 10 seeds
  [abl-lambda0]="-S train.saturation_weight=0"              # no saturation penalty
  [abl-bn-layers]="-S network.bn_placement=every-layer"     # as the DDPG paper placed it
  [abl-bn-fixed]="-S network.bn_placement=fixed"            # the ERD's mean and std, fixed
  [abl-bn-none]="-S network.batch_norm=false"               # no normalisation
  [abl-action-input]="-S network.critic_action=input"       # the action at the critic's layer 1
  [abl-tanh]="-S network.actor_output=tanh"                 # pi = 5 tanh(.), bounded at the penalty's bound
  [erd-s0]="-S collect.seed=0"
  [erd-s1]="-S collect.seed=1"
  [erd-s2]="-S collect.seed=2"
  [dec-erd0-unrelated]=""
  [dec-erd0-redundant]=""
  [dec-fixed-unrelated]="-S network.bn_placement=fixed"
  [dec-fixed-redundant]="-S network.bn_placement=fixed"
  [dec-erd1]="-S collect.seed=1"
  [dec-erd2]="-S collect.seed=2"
  [dec-erd1-fixed]="-S collect.seed=1 -S network.bn_placement=fixed"
  [dec-erd2-fixed]="-S collect.seed=2 -S network.bn_placement=fixed"
  # why batch norm costs DDPG (why-*): DDPG alone, ERD 0's 30K o_unrelated, 10 seeds, one change
  # each against dec-erd0-unrelated's DDPG (its defaults)
  [why-bn-affine]="-S network.bn_affine=false"            # scale 1 and shift 0, not learned
  [why-bn-actor-loss]="-S network.bn_actor_loss=running"  # the critic's running statistics in the actor's loss
  [why-bn-momentum]="-S network.bn_momentum=0.001"        # running statistics 10x slower
  [why-bn-target]="-S network.bn_target=batch"            # the targets normalise with each batch
  [octo-abl-defaults]=""
  [octo-abl-lambda0]="-S train.saturation_weight=0"
  [octo-abl-lambda500]="-S train.saturation_weight=500"
  # the exploration before the 5-std rule: sigma 0.15 (std 0.48 before the clip), from the centre
  [octo-abl-before]="-S octopus.ou.std_fraction=0.9608 -S octopus.ou.start=centre"
  [octo-abl-std0.2]="-S octopus.ou.std_fraction=0.4"   # std 0.2 around 0.5
  [octo-abl-std0.3]="-S octopus.ou.std_fraction=0.6"   # std 0.3 around 0.5
)
ORDER=(arm-before arm-defaults arm-damping arm-dt arm-bn octo-pretrain octo-target-gradient
       abl-defaults abl-lambda0 abl-bn-layers abl-bn-fixed abl-bn-none abl-action-input abl-tanh
       erd-s0 erd-s1 erd-s2
       dec-erd0-unrelated dec-erd0-redundant dec-fixed-unrelated dec-fixed-redundant
       dec-erd1 dec-erd2 dec-erd1-fixed dec-erd2-fixed
       why-bn-affine why-bn-actor-loss why-bn-momentum why-bn-target
       octo-abl-defaults octo-abl-lambda0 octo-abl-lambda500 octo-abl-before octo-abl-std0.2
       octo-abl-std0.3)

run() {
  local name=$1 targets extra=""
  case $name in
    arm-*) targets=("${ARM[@]}") ;;
    abl-*) targets=("${ABL[@]}"); extra=$ABL_SET ;;
    erd-*) targets=("${ERDS[@]}") ;;
    dec-*)
      DEC=(); extra=$DEC_SET
      case $name in
        dec-erd0-*) dec_targets "ddpg mlddpg" "${name#dec-erd0-}" "15000 30000 90000" ;;
        dec-fixed-*) dec_targets ddpg "${name#dec-fixed-}" "15000 30000 90000" ;;
        *-fixed) dec_targets ddpg unrelated 30000 ;;
        *) dec_targets "ddpg mlddpg" unrelated 30000 ;;
      esac
      targets=("${DEC[@]}") ;;
    why-*) DEC=(); extra=$DEC_SET; dec_targets ddpg unrelated 30000; targets=("${DEC[@]}") ;;
    octo-abl-*) targets=("${OCTO_BOTH[@]}") ;;
    *) targets=("${OCTO[@]}") ;;
  esac
  echo "== fidelity experiment $name: ${CHANGE[$name]:-(the defaults)}"
  # dvc exp run leaves the experiment's params.yaml and dvc.lock in the workspace: start each
  # experiment from the committed ones, so no change leaks into the next
  git checkout -q HEAD -- params.yaml dvc.lock
  eval dvc exp run -n "fid-$name" "$PAPER_SET" "$extra" "${CHANGE[$name]}" "${targets[@]}"
  rm -rf "$OUT/$name.tmp" && mkdir -p "$OUT/$name.tmp"
  for t in "${targets[@]}"; do
    local stem=${t#*@} dir
    case $t in
      *eval@*) dir=data/eval/$stem ;;
      octopus-mlddpg@*) dir=data/runs/$stem-mlddpg ;;
      octopus-ddpg@*) dir=data/runs/$stem-ddpg ;;
      ddpg@*|mlddpg@*) dir=data/runs/$stem-${t%@*} ;;
    esac
    mkdir -p "$OUT/$name.tmp/$(dirname "$dir")"
    cp -r "$dir" "$OUT/$name.tmp/$dir"
  done
  find "$OUT/$name.tmp" \( -name '*.rrd' -o -name 'checkpoint*.pt' \) -delete
  rm -rf "${OUT:?}/$name" && mv "$OUT/$name.tmp" "$OUT/$name"
}

for name in "${@:-${ORDER[@]}}"; do run "$name"; done
