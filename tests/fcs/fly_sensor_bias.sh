#!/usr/bin/env bash
# The sensor consistency check as a user switches it on, through `midaas fly`: designed on the
# clean aircraft's export while the full-stores truth flies the tracking task, a 1 s bias on
# the pitch-rate sensor at 10 s is flagged within 0.25 s and nothing is flagged before it
# starts or after it has been gone 0.5 s.
#   fly_sensor_bias.sh MIDAAS_BIN FCS_CONFIG TRACKING_SCENARIO WORK_DIR
set -euo pipefail
midaas=$1 config=$2 scenario=$3 work=$4
mkdir -p "$work"
"$midaas" model export --config clean --out "$work/clean.mat" >/dev/null
sed "s#\"sensor_consistency_models\": \[\]#\"sensor_consistency_models\": [\"$work/clean.mat\"]#" \
  "$config" >"$work/fcs.json"
grep -q "\"sensor_consistency_models\": \[\"$work/clean.mat\"\]" "$work/fcs.json" || {
  echo "FAIL: could not switch the check on in a copy of $config" >&2
  exit 1
}
# The tracking task with the bias: its JSON, events appended before the closing brace.
sed '$ s/}[[:space:]]*$//' "$scenario" >"$work/task.json"
cat >>"$work/task.json" <<'JSON'
, "events": [{"time_s": 10, "type": "sensor_bias", "channel": "cg_q", "value": 0.02},
             {"time_s": 11, "type": "sensor_restore", "channel": "cg_q"}]}
JSON
"$midaas" fly --seconds 20 --fcs-config "$work/fcs.json" --scenario "$work/task.json" \
  --out "$work/fly.csv" | tee "$work/fly.txt"
grep -q "^sensor consistency: " "$work/fly.txt" || { echo "FAIL: the check did not run" >&2; exit 1; }
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
  { t = $col["t_s"]; f = $col["sensors_flagged"] }
  f > 0 && first == "" { first = t }
  f > 0 { last = t; n++ }
  f > 0 && (t < 10 || t > 11.5) { bad = bad " " t }
  END {
    printf "flagged %d steps, from %s s to %s s\n", n, first, last
    if (first == "" || first > 10.25) { print "FAIL: the bias was not flagged within 0.25 s"; exit 1 }
    if (bad != "") { print "FAIL: flagged with no bias at" substr(bad, 1, 80); exit 1 }
  }' "$work/fly.csv"
