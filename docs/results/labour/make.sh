#!/bin/sh
# Reproduces this folder (docs/RESULTS.md "Generalisation studies"): P+/P- under contact against the number of paired demos.
# Every run records its episodes into a scratch catalog ($SEEDUMI_STUDY_DATA, else a new
# temporary folder); the table and the plot are rewritten here after each run.
set -e
cd "$(dirname "$0")/../../.."
SEEDUMI=${SEEDUMI:-build/app/cli/seedumi}
DATA=${SEEDUMI_STUDY_DATA:-$(mktemp -d)}
"$SEEDUMI" --data "$DATA" calibrate study labour --demos 5,10,25,50 --scale tiny --seed 1 --f-epochs 30 --g-epochs 30 --finetune-epochs 30 \
  --out docs/results/labour
