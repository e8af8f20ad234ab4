#!/bin/sh
# Reproduces this folder (docs/RESULTS.md "Leave one object out"): the rubber ball left out of
# paired training at QUICK scale (one run; the whole study at quick is ~1 h here).
set -e
cd "$(dirname "$0")/../../.."
SEEDUMI=${SEEDUMI:-build/app/cli/seedumi}
DATA=${SEEDUMI_STUDY_DATA:-$(mktemp -d)}
"$SEEDUMI" --data "$DATA" calibrate study leave-one-out --objects rubber_ball --scale quick --seed 1 \
  --out docs/results/leave-one-out-quick
