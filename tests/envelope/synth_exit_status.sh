#!/usr/bin/env bash
# `midaas synth` on the exported reference aircraft (gusts, turbulence filter, sensor noise and
# actuators declared): the documented exit statuses and the gain file written only for a safe set.
#   0 every damping goal met, 5 a safe set written that misses a goal, 4 no safe set (no file);
#   a set refused for loop margins alone is searched again with the margins judged.
# Usage: synth_exit_status.sh MIDAAS_BIN WORK_DIR
set -euo pipefail
midaas=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
"$midaas" model export --out "$work/fa18c.mat" > /dev/null

# run EXPECTED_STATUS NAME ARGS...: the status must be EXPECTED_STATUS; the output goes to NAME.log
run() {
  local want=$1 name=$2
  shift 2
  local got=0
  "$midaas" synth --model "$work/fa18c.mat" "$@" > "$work/$name.log" 2>&1 || got=$?
  if [ "$got" -ne "$want" ]; then
    echo "FAIL: $name exited $got, expected $want"
    cat "$work/$name.log"
    exit 1
  fi
}

# Defaults: a safe set, written, that says which goal it misses and why.
run 5 defaults --out "$work/G.mat"
grep -q "safety envelope: all .* checks passed" "$work/defaults.log"
grep -q "safe set written; some damping goals not met" "$work/defaults.log"
grep -Eq "best safe|left out" "$work/defaults.log"
[ -f "$work/G.mat" ] && [ -f "$work/G.json" ] || { echo "FAIL: no gain file for a safe set"; exit 1; }
grep -q '"goals_met": false' "$work/G.json"

# A goal every target reaches inside the envelope: exit 0.
echo '{"target_damping": 0.03, "targets": {"frequencies_hz": [5.58]}}' > "$work/low_goal.json"
run 0 low_goal --config "$work/low_goal.json" --out "$work/G_low.mat"
[ -f "$work/G_low.mat" ] || { echo "FAIL: no gain file for a set meeting its goals"; exit 1; }

# A margin the default set misses (its aileron gain margin is 28.8 dB): the search runs again
# with the margins judged and gives a safe set that keeps them, short of a goal.
echo '{"validation": {"gain_margin_db": 35}}' > "$work/margin.json"
run 5 margin --config "$work/margin.json" --out "$work/G_margin.mat"
grep -q "outside the envelope for loop margins alone: searched again with them judged" \
  "$work/margin.log"
grep -q "safety envelope: all .* checks passed" "$work/margin.log"
grep -q "gain margin" "$work/margin.log"
[ -f "$work/G_margin.mat" ] || { echo "FAIL: no gain file for the margin-limited safe set"; exit 1; }

# An envelope nothing fits (no surface activity allowed): no safe set, nothing written.
echo '{"validation": {"activity_authority_share": 1e-12}}' > "$work/no_room.json"
run 4 no_room --config "$work/no_room.json" --out "$work/G_none.mat"
grep -q "no gain file written" "$work/no_room.log"
[ ! -e "$work/G_none.mat" ] || { echo "FAIL: a gain file was written without a safe set"; exit 1; }
echo "synth exit statuses: 0, 5 and 4 as documented"
