#!/bin/sh
# Makes the example report of docs/EVALUATION.md in a scratch data folder (run
# from the repository root): a 2 tasks x 1 backbone x 2 conditions campaign of
# 3 one-second rollouts a cell, T a replay policy, P+ the test openpi server.
# The rollouts run on the default robot scene (no detector there yet), so
# their labels are set below by this script, to show a filled report: they
# are an illustration, not a measurement.
set -e
SEEDUMI=${SEEDUMI:-build/app/cli/seedumi}
DATA=${1:-/tmp/seedumi-eval-example}
OUT=$(dirname "$0")
rm -rf "$DATA"; mkdir -p "$DATA"
# The local openpi-protocol test server as the P+ policy; one of its rollouts
# is the T cells' replay policy.
/usr/bin/python3 tests/drivers/policy/fake_policy_server.py --horizon 16 --action-dim 26 > "$DATA/server.log" 2>&1 &
server=$!
trap 'kill $server' EXIT
until grep -q "PORT " "$DATA/server.log"; do kill -0 $server; sleep 0.2; done
uri=ws://127.0.0.1:$(sed -n 's/.*PORT \([0-9]*\).*/\1/p' "$DATA/server.log" | head -1)
src=$($SEEDUMI --data "$DATA" --json rollout --policy "$uri" --duration-s 1 \
  | python3 -c 'import json,sys; print(json.load(sys.stdin)["results"][0]["uid"])')
cat > "$DATA/campaign.json" <<JSON
{"name": "example", "tasks": ["ball_throwing", "air_freshener_spray"], "backbones": ["fake"],
 "conditions": [{"condition": "T"}, {"condition": "P+", "mapping": "map-example"}],
 "rollouts_per_cell": 3, "seed": 1, "duration_s": 1,
 "cells": [
  {"task": "ball_throwing", "backbone": "fake", "condition": "T", "policy": "replay:$src"},
  {"task": "ball_throwing", "backbone": "fake", "condition": "P+", "policy": "$uri"},
  {"task": "air_freshener_spray", "backbone": "fake", "condition": "T", "policy": "replay:$src"},
  {"task": "air_freshener_spray", "backbone": "fake", "condition": "P+",
   "policy": "$uri"}]}
JSON
$SEEDUMI --data "$DATA" eval run "$DATA/campaign.json"
# Illustrative labels (see above): every other T rollout fails, P+ all succeed but one.
i=0
for uid in $($SEEDUMI --data "$DATA" eval status example --json | python3 -c '
import json,sys
for r in json.load(sys.stdin)["rollouts"]:
    if r["counts"]: print(r["condition"] + ":" + r["episode"])'); do
  i=$((i+1)); cond=${uid%%:*}; ep=${uid#*:}
  if [ "$cond" = "T" ]; then l=$([ $((i % 2)) = 0 ] && echo success || echo failure)
  else l=$([ $i = 12 ] && echo failure || echo success); fi
  $SEEDUMI --data "$DATA" label "$ep" "$l"
done
$SEEDUMI --data "$DATA" eval status example
$SEEDUMI --data "$DATA" eval report example --out "$OUT"
