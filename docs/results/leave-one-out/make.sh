#!/bin/sh
# Reproduces this folder (docs/RESULTS.md "Generalisation studies"): each calibration object left out of paired training in turn.
# Every run records its episodes into a scratch catalog ($SEEDUMI_STUDY_DATA, else a new
# temporary folder); the table and the plot are rewritten here after each run.
set -e
cd "$(dirname "$0")/../../.."
SEEDUMI=${SEEDUMI:-build/app/cli/seedumi}
DATA=${SEEDUMI_STUDY_DATA:-$(mktemp -d)}
"$SEEDUMI" --data "$DATA" calibrate study leave-one-out --scale tiny --seed 1 --f-epochs 30 --g-epochs 30 --finetune-epochs 30 \
  --out docs/results/leave-one-out
