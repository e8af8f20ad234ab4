#!/bin/sh
# The replay baseline of paper Table 1 on the sim tasks, measured (docs/EVALUATION.md):
# spray, ball and wipe x backbone "replay" x T, P- and P+, 3 rollouts a cell, every rollout
# labelled by its task's detector. The "policies" replay one recorded demo open loop: T a
# teleoperation demo's robot commands, P-/P+ a human demo's encoders through the P- / P+
# mapping (the export's actions). Rollout 0 of each cell starts where its demo did (collect
# seed 1, episode 0), rollouts 1 and 2 from other draws: no policy that ignores what it sees
# should get those, which is what a lower baseline is for.
# Usage (repository root): docs/results/eval-sim-replay/make.sh CALIBRATED_DATA_DIR [SCRATCH]
#   CALIBRATED_DATA_DIR: a data folder where `seedumi calibrate all --scale quick --save
#   --activate` ran (its P+ mapping is used; it is copied, not changed).
set -e
SEEDUMI=${SEEDUMI:-build/app/cli/seedumi}
SRC=$1
DATA=${2:-/tmp/seedumi-eval-sim-replay}
OUT=$(dirname "$0")
rm -rf "$DATA"; cp -a "$SRC" "$DATA"
py() { /usr/bin/python3 -c "$1"; }
pplus=$($SEEDUMI --data "$DATA" --json mapping list | py 'import json,sys
print([m["uid"] for m in json.load(sys.stdin) if m["kind"] == "p_plus"][0])')
# P-: f_theta0 fitted on a fresh babbling run (the P+ run's own may have been pruned).
babbling=$($SEEDUMI --data "$DATA" --json calibrate babble --rig sim | py 'import json,sys
print(json.load(sys.stdin)["episode_uid"])')
pminus=$($SEEDUMI --data "$DATA" --json calibrate fit --babbling "$babbling" | py 'import json,sys
print(json.load(sys.stdin)["uid"])')
echo "P+ $pplus  P- $pminus" >&2
first_uid() { py 'import json,sys; print(json.load(sys.stdin)["results"][0]["uid"])'; }
cells=""
for task in spray ball wipe; do
  human=$($SEEDUMI --data "$DATA" --json collect --task $task --method human --episodes 1 --seed 1 | first_uid)
  teleop=$($SEEDUMI --data "$DATA" --json collect --task $task --method teleop --mapping "$pplus" --episodes 1 --seed 1 | first_uid)
  cells="$cells{\"task\": \"$task\", \"backbone\": \"replay\", \"condition\": \"T\", \"policy\": \"replay:$teleop\"},
  {\"task\": \"$task\", \"backbone\": \"replay\", \"condition\": \"P-\", \"policy\": \"replay:$human\"},
  {\"task\": \"$task\", \"backbone\": \"replay\", \"condition\": \"P+\", \"policy\": \"replay:$human\"},
  "
done
cat > "$DATA/campaign.json" <<JSON
{"name": "sim-replay-baseline", "tasks": ["spray", "ball", "wipe"], "backbones": ["replay"],
 "conditions": [{"condition": "T"}, {"condition": "P-", "mapping": "$pminus"},
                {"condition": "P+", "mapping": "$pplus"}],
 "rollouts_per_cell": 3, "seed": 1,
 "cells": [${cells%,*}]}
JSON
$SEEDUMI --data "$DATA" eval run "$DATA/campaign.json"
$SEEDUMI --data "$DATA" eval report sim-replay-baseline --out "$OUT"
$SEEDUMI --data "$DATA" eval efficiency --campaign sim-replay-baseline --out "$OUT"
cp "$DATA/campaign.json" "$OUT/campaign.json"
