#!/usr/bin/env bash
# Wall time of the quick default (params.yaml as committed) through `dvc repro` and through
# `mlddpg sweep` (a local Ray on this machine's cores), each in a fresh clone of HEAD with an
# empty DVC cache, one after the other; then checks that both wrote the same curves.
# Usage: tools/sweep_vs_repro.sh [WORKDIR]   (README "Beyond one machine")
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
WORK=${1:-$(mktemp -d)}
BIN=$ROOT/.venv/bin
export PATH=$BIN:$PATH DVC_NO_ANALYTICS=1
for how in repro sweep; do
  rm -rf "$WORK/$how" && git clone -q "$ROOT" "$WORK/$how"
  cd "$WORK/$how"
  export DVC_SITE_CACHE_DIR=$WORK/$how/.dvc/site-cache
  start=$(date +%s.%N)
  if [[ $how == repro ]]; then dvc repro -q > "$WORK/$how.log" 2>&1; else mlddpg sweep > "$WORK/$how.log" 2>&1; fi
  end=$(date +%s.%N)
  printf '%s: %.0f s\n' "$how" "$(echo "$end - $start" | bc)" | tee -a "$WORK/times.txt"
done
cd "$WORK"
same=1
for f in $(cd repro && find data -name curve.csv | sort); do cmp -s "repro/$f" "sweep/$f" || same=0; done
cmp -s repro/data/report/report.md sweep/data/report/report.md || same=0
if [[ $same == 1 ]]; then
  echo "byte-identical curve.csv files ($(cd repro && find data -name curve.csv | wc -l)) and the same report"
else
  echo "the two pipelines wrote different results"; exit 1
fi
