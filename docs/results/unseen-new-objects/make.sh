#!/bin/sh
# Reproduces this folder (docs/RESULTS.md "Objects in no calibration set"): the two data-file
# objects that are in no calibration set (resources/sim/objects/screwdriver_handle.json and
# soft_pad.json), evaluated only, with all five calibration objects trained.
# Every run records its episodes into a scratch catalog ($SEEDUMI_STUDY_DATA, else a new
# temporary folder); the table and the plot are rewritten here after each run.
set -e
cd "$(dirname "$0")/../../.."
SEEDUMI=${SEEDUMI:-build/app/cli/seedumi}
DATA=${SEEDUMI_STUDY_DATA:-$(mktemp -d)}
"$SEEDUMI" --data "$DATA" calibrate study unseen --objects screwdriver_handle,soft_pad --scale tiny --seed 1 --f-epochs 30 --g-epochs 30 --finetune-epochs 30 \
  --out docs/results/unseen-new-objects
