#!/usr/bin/env bash
# Copy a finished `make paper` run's outputs into docs/results (the committed results), keeping
# the previous ones under docs/results/previous/ (what changed is read side by side there).
# Usage: tools/publish_results.sh   (from the project root, after `make paper`)
set -euo pipefail
cd "$(dirname "$0")/.."
R=docs/results
P=$R/previous
rm -rf "$P" && mkdir -p "$P/controls" "$P/representation"
cp $R/report.md $R/metrics.json $R/params.yaml $R/dvc.lock $R/stage_times.md "$P/"
cp -r $R/controls/report-30000 $R/controls/tau-report-30000 "$P/controls/"
cp $R/representation/report.md $R/representation/metrics.json "$P/representation/"
# the run: its report, metrics and figures; the exact params and lock it ran on
cp data/report/report.md data/report/metrics.json $R/
cp data/report/figures/fig3-*.png $R/figures/
for run in arm2-unrelated-30000 octopus-unrelated-90000; do
  for algo in ddpg mlddpg; do
    cp data/eval/$run-$algo/fig4.png $R/figures/fig4-$run-$algo.png
    cp data/eval/$run-$algo/eval.json $R/figures/eval-$run-$algo.json
  done
done
for rep in report-30000 tau-report-30000; do
  rm -rf $R/controls/$rep && mkdir -p $R/controls/$rep
  cp -r data/controls/$rep/report.md data/controls/$rep/metrics.json data/controls/$rep/figures \
    $R/controls/$rep/
done
cp data/eval/control-arm2-state-30000-mlddpg/eval.json $R/controls/eval-arm2-state-30000-mlddpg.json \
  2>/dev/null || true
rm -rf $R/representation/figures && mkdir -p $R/representation
cp -r data/representation/report/report.md data/representation/report/metrics.json \
  data/representation/report/figures $R/representation/
mkdir -p $R/representation/layer1
cp data/eval/arm2-unrelated-30000-mlddpg/representation.png \
  $R/representation/layer1/arm2-unrelated-30000-mlddpg-predictive.png
for obj in reconstruction reward inverse; do
  cp data/representation/eval/arm2-unrelated-30000-mlddpg-$obj/representation.png \
    $R/representation/layer1/arm2-unrelated-30000-mlddpg-$obj.png
done
cp data/.paper-params.yaml $R/params.yaml && cp data/.paper-dvc.lock $R/dvc.lock
.venv/bin/python tools/stage_times.py --table data/paper-run.log > $R/stage_times.md
echo "published into $R (previous results in $P)"
