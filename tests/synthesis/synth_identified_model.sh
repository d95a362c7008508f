#!/usr/bin/env bash
# `midaas synth` on an identified (discrete) model: it converts it to continuous time and runs
# the synthesis on it (whatever the verdict) instead of refusing the model. With --disturbances
# it keeps the exported aircraft's gust feed-through out of the blends (the identified model
# cannot know it), with --rigid-outputs the exported rigid-body output directions (from the sensor
# positions), with --check-on the whole envelope on the export too (a model whose actuators act
# the other way leaves no safe set at a fixed rho: exit 4, no gain file); a donor over other sensors, or without
# what is asked of it, is refused by name; a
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
# The gusts are kept out: ||G Dw|| relative to ||G|| ||Dw|| (Frobenius) at roundoff.
/usr/bin/python3 - "$work/G_gusts.json" "$work/nominal.json" <<'PY'
import json, sys
import numpy as np
G = np.array(json.load(open(sys.argv[1]))["G"])
Dw = np.array(json.load(open(sys.argv[2]))["Dw"])
rel = np.linalg.norm(G @ Dw) / (np.linalg.norm(G) * np.linalg.norm(Dw))
print("relative ||G Dw||:", rel)
sys.exit(0 if np.linalg.norm(G) > 0 and rel < 1e-6 else 1)
PY
# This small design lies inside the envelope: its verdict carries the check, passed.
check_passed() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import json, sys
checks = {c["name"]: c for c in json.load(open(sys.argv[1]))["checks"]}
c = checks[sys.argv[2]]
print(sys.argv[2] + ":", c["passed"], c["value"])
sys.exit(0 if c["passed"] and c["value"] < 1e-6 else 1)
PY
}
set +e
"$midaas" synth --model "$work/id.mat" --modes 5.6 --rigid-outputs "$work/nominal.json" \
  --check-on "$work/nominal.json" --out "$work/G_rigid.mat" >"$work/synth_rigid.log" 2>&1
set -e
cat "$work/synth_rigid.log"
grep -q "rigid-body output directions kept out of every blend (L R = 0): 12 from" \
  "$work/synth_rigid.log"
check_passed "$work/G_rigid.json" "rigid-body outputs"
/usr/bin/python3 - "$work/G_rigid.json" "closed-loop stability on $work/nominal.json" <<'PY'
import json, sys
c = {c["name"]: c for c in json.load(open(sys.argv[1]))["checks"]}[sys.argv[2]]
print(sys.argv[2] + ":", c["passed"], c["value"])
sys.exit(0 if c["passed"] and c["value"] < 0 else 1)
PY
/usr/bin/python3 - "$work" <<'PY'
import json, sys
import numpy as np
j = json.load(open(sys.argv[1] + "/nominal.json"))
j["B"], j["D"] = (-np.array(j[k]) for k in ("B", "D"))
j["B"], j["D"] = j["B"].tolist(), j["D"].tolist()
json.dump(j, open(sys.argv[1] + "/reversed.json", "w"))
PY
rc=0
# At a fixed rho (no search backing the gain off) the design is outside the envelope there.
"$midaas" synth --model "$work/id.mat" --modes 5.6 --rho 1e-3 --rigid-outputs "$work/nominal.json" \
  --check-on "$work/reversed.json" --out "$work/G_reversed.mat" >"$work/synth_reversed.log" 2>&1 ||
  rc=$?
cat "$work/synth_reversed.log"
# Three commands, not an && chain: set -e does not stop on a failure before the last of a chain.
if [ "$rc" -ne 4 ]; then
  echo "FAIL: synth --check-on a reversed-actuator model exited $rc, expected 4"
  exit 1
fi
grep -qF "stability on $work/reversed.json" "$work/synth_reversed.log"
if [ -e "$work/G_reversed.mat" ]; then
  echo "FAIL: synth wrote a gain file for a set that fails --check-on"
  exit 1
fi
# Refused: a donor whose sensors differ (one output renamed), and one without what is asked.
/usr/bin/python3 - "$work" <<'PY'
import json, sys
j = json.load(open(sys.argv[1] + "/nominal.json"))
j["output_names"][4] = "renamed"
json.dump(j, open(sys.argv[1] + "/other_sensors.json", "w"))
j = json.load(open(sys.argv[1] + "/nominal.json"))
for k in ("Bw", "Dw", "disturbance_names", "rigid_outputs"):
    del j[k]
json.dump(j, open(sys.argv[1] + "/bare.json", "w"))
PY
expect_refused() {
  local flag=$1 donor=$2 why=$3 rc=0
  "$midaas" synth --model "$work/id.mat" --modes 5.6 "$flag" "$work/$donor" \
    >"$work/refused.log" 2>&1 || rc=$?
  cat "$work/refused.log"
  [ "$rc" -eq 2 ] && grep -qF -- "$flag $work/$donor: $why" "$work/refused.log"
}
for flag in --disturbances --rigid-outputs --check-on; do
  expect_refused "$flag" other_sensors.json "output 5 is 'renamed' there"
done
expect_refused --disturbances bare.json "declares no disturbance inputs"
expect_refused --rigid-outputs bare.json "declares no rigid_outputs"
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
