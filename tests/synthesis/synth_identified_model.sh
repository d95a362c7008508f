#!/usr/bin/env bash
# `midaas synth` on an identified (discrete) model: it converts it to continuous time and runs
# the synthesis on it (whatever the verdict) instead of refusing the model.
#   synth_identified_model.sh MIDAAS SCENARIO_DIR WORK_DIR
set -euo pipefail
midaas=$1 scenarios=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
"$midaas" sim --scenario "$scenarios/identification.json" --seconds 8 --out "$work/run.mat" >/dev/null
"$midaas" identify --data "$work/run.mat" --inputs stabilator_cmd,aileron_cmd,rudder_cmd \
  --order 16 --out "$work/id.mat" >/dev/null
set +e
"$midaas" synth --model "$work/id.mat" --modes 5.6 >"$work/synth.log" 2>&1
set -e
cat "$work/synth.log"
grep -q "converted to continuous time" "$work/synth.log"
if grep -q "convert with d2c" "$work/synth.log"; then
  echo "FAIL: the discrete model reached the synthesis unconverted"
  exit 1
fi
grep -Eq "^1 +[0-9.]+ |mode [0-9.]+ Hz" "$work/synth.log"  # the design ran on it
