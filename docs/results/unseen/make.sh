#!/bin/sh
# Reproduces this folder (docs/RESULTS.md "Generalisation studies"): the marker pen and the foam cylinder in no calibration set (the sim has no other objects yet).
# Every run records its episodes into a scratch catalog ($SEEDUMI_STUDY_DATA, else a new
# temporary folder); the table and the plot are rewritten here after each run.
set -e
cd "$(dirname "$0")/../../.."
SEEDUMI=${SEEDUMI:-build/app/cli/seedumi}
DATA=${SEEDUMI_STUDY_DATA:-$(mktemp -d)}
"$SEEDUMI" --data "$DATA" calibrate study unseen --objects marker_pen,foam_cylinder --scale tiny --seed 1 --f-epochs 30 --g-epochs 30 --finetune-epochs 30 \
  --out docs/results/unseen
