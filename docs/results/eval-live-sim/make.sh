#!/bin/sh
# The live-rollout figures of docs/EVALUATION.md ("On the robot"): an operator-paced campaign
# on the live sim rig, driven on a pseudo-terminal by drive.py (Enter at each start prompt,
# the labels s, f, s). Run from the repository root after building; writes run.log here.
#   sh docs/results/eval-live-sim/make.sh [BUILD_DIR]
set -e
BUILD=${1:-build}
HERE=docs/results/eval-live-sim
DATA=$(mktemp -d)/data
"$BUILD/app/cli/seedumi" --data "$DATA" --json teleop --debug-sim-ideal-mapping --record \
  --duration-s 2 </dev/null >"$DATA.teleop.json" 2>/dev/null
UID_=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['episode']['uid'])" \
  "$DATA.teleop.json")
cat >"$DATA.campaign.json" <<JSON
{"name": "live", "tasks": ["ball_throwing"], "backbones": ["replay"],
 "conditions": [{"condition": "T"}], "rollouts_per_cell": 3, "duration_s": 5,
 "execution": {"mode": "receding", "execute_steps": 8, "horizon": 16},
 "cells": [{"task": "ball_throwing", "backbone": "replay", "condition": "T",
            "policy": "replay:$UID_"}]}
JSON
LABELS=sfs python3 "$HERE/drive.py" "$BUILD/app/cli/seedumi" --data "$DATA" eval run \
  "$DATA.campaign.json" --rig sim | tee "$HERE/run.log"
