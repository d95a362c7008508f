#!/usr/bin/env bash
# `midaas synth` on an identified (discrete) model: it converts it to continuous time and runs
# the synthesis on it (whatever the verdict) instead of refusing the model. With --disturbances
# it keeps the exported aircraft's gust feed-through out of the blends (the identified model
# cannot know it); a donor over other sensors, or without disturbances, is refused by name; a
# discrete model with its own disturbances converts them with its inputs.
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

"$midaas" model export --aircraft fa18c --config full-stores --out "$work/nominal.json" >/dev/null 2>&1
set +e
"$midaas" synth --model "$work/id.mat" --modes 5.6 --disturbances "$work/nominal.json" \
  --out "$work/G_gusts.mat" >"$work/synth_gusts.log" 2>&1
set -e
cat "$work/synth_gusts.log"
grep -q "kept out of every blend (L Dw = 0): gust_u_m_s gust_v_m_s gust_w_m_s (from" \
  "$work/synth_gusts.log"
grep -Eq "^1 +[0-9.]+ |mode [0-9.]+ Hz" "$work/synth_gusts.log"
# This small design validates: its verdict carries the feed-through check, passed.
/usr/bin/python3 - "$work/G_gusts.json" <<'PY'
import json, sys
checks = {c["name"]: c for c in json.load(open(sys.argv[1]))["checks"]}
c = checks["disturbance feed-through"]
print("disturbance feed-through:", c["passed"], c["value"])
sys.exit(0 if c["passed"] and c["value"] < 1e-6 else 1)
PY
# Refused: a donor whose sensors differ (one output renamed), and one without disturbances.
/usr/bin/python3 - "$work" <<'PY'
import json, sys
j = json.load(open(sys.argv[1] + "/nominal.json"))
j["output_names"][4] = "renamed"
json.dump(j, open(sys.argv[1] + "/other_sensors.json", "w"))
for k in ("Bw", "Dw", "disturbance_names"):
    del j[k]
json.dump(j, open(sys.argv[1] + "/no_gusts.json", "w"))
PY
expect_refused() {
  local donor=$1 why=$2 rc=0
  "$midaas" synth --model "$work/id.mat" --modes 5.6 --disturbances "$work/$donor" \
    >"$work/refused.log" 2>&1 || rc=$?
  cat "$work/refused.log"
  [ "$rc" -eq 2 ] && grep -qF -- "--disturbances $work/$donor: $why" "$work/refused.log"
}
expect_refused other_sensors.json "output 5 is 'renamed' there"
expect_refused no_gusts.json "declares no disturbance inputs"
# A discrete model that declares its own disturbances: converted together with its inputs
# (inverse ZOH of [B Bw]) and kept out of the blends under their names.
/usr/bin/python3 - "$work" <<'PY'
import json, sys
import numpy as np
from scipy.linalg import expm
j = json.load(open(sys.argv[1] + "/nominal.json"))
A, B, Bw = (np.array(j[k]) for k in ("A", "B", "Bw"))
n, m, q = A.shape[0], B.shape[1], Bw.shape[1]
M = np.zeros((n + m + q, n + m + q))
M[:n, :n], M[:n, n:] = A, np.hstack([B, Bw])
E = expm(M * 0.004)
j["A"], j["B"], j["Bw"], j["Ts"] = E[:n, :n].tolist(), E[:n, n:n + m].tolist(), E[:n, n + m:].tolist(), 0.004
json.dump(j, open(sys.argv[1] + "/discrete.json", "w"))
PY
set +e
"$midaas" synth --model "$work/discrete.json" --modes 5.6 >"$work/synth_discrete.log" 2>&1
set -e
cat "$work/synth_discrete.log"
grep -q "converted to continuous time" "$work/synth_discrete.log"
grep -q "kept out of every blend (L Dw = 0): gust_u_m_s gust_v_m_s gust_w_m_s$" \
  "$work/synth_discrete.log"
grep -Eq "^1 +[0-9.]+ " "$work/synth_discrete.log"
