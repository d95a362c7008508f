#!/usr/bin/env bash
# The adaptive path end to end, through the command line: 20 s of the identification flight
# (`midaas sim`), a 30-state model identified from it (`midaas identify`), MIDAAS gains for the
# 5.58 and 8.01 Hz modes synthesised on that model with the blends keeping out the rigid-body
# output directions of the sensor positions and the gust feed-through (`--rigid-outputs` and
# `--disturbances` from the model export: an identified model knows neither; the safety envelope
# on the identified model and on the export, `--check-on`, must hold, or no gain file is
# written), then flown in the tracking task's
# turbulence (`midaas fly`, lockstep) against SAS only: stable, rigid tracking within 5 %, no
# surface at its limits more often, both modes damped more and their resonant response lower on
# the truth, 5.58 Hz at zeta >= 0.08.
#   fly_identified_midaas.sh MIDAAS_BIN SCENARIO_DIR WORK_DIR
set -euo pipefail
midaas=$1 scenarios=$2 work=$3
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work" && mkdir -p "$work"
cd "$work"
"$midaas" sim --scenario "$scenarios/identification.json" --seconds 20 --out run.mat >/dev/null
"$midaas" identify --data run.mat --inputs stabilator_cmd,aileron_cmd,rudder_cmd \
  --config "$scenarios/identification_options.json" --out id.mat >identify.log
"$midaas" model export --aircraft fa18c --config full-stores --out nominal.json >/dev/null
rc=0
"$midaas" synth --model id.mat --modes 5.6,8.0 --rigid-outputs nominal.json \
  --disturbances nominal.json --check-on nominal.json --out G.mat >synth.log || rc=$?
if [ "$rc" -ne 0 ] && [ "$rc" -ne 5 ]; then
  echo "FAIL: midaas synth exited $rc (0: goals met, 5: safe set short of a goal)" >&2
  cat synth.log >&2
  exit 1
fi
grep -q "kept out of every blend (L Dw = 0): gust_u_m_s gust_v_m_s gust_w_m_s" synth.log
grep -q "rigid-body output directions kept out of every blend (L R = 0): 12 from" synth.log
grep -q "safety envelope: all .* checks passed" synth.log
/usr/bin/python3 -c "import json, sys; c = {c['name']: c for c in json.load(open('G.json'))['checks']}
sys.exit(0 if c['closed-loop stability on nominal.json']['passed'] else 1)"
secs=10
"$midaas" fly --gains none --modes-of G.mat --seconds $secs --summary sas.json >/dev/null
"$midaas" fly --gains G.mat --seconds $secs --summary midaas.json >midaas.log
/usr/bin/python3 - "$here" <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
from fly_checks import check, flies_like_sas_and_damps, load, passed
sas, mid = load("sas.json", "midaas.json")
# Held to the envelope on the export too (moderate turbulence), the identified set does not take
# a mode to zeta 0.10 (8.01 Hz: the rudder-rate bound); what it must do is fly like SAS only and
# add damping where the envelope lets it.
flies_like_sas_and_damps(sas, mid, min_damped=0)
for m, s in zip(mid["modes"], sas["modes"]):
    check(f"{m['hz']:.2f} Hz damped on the truth", m["zeta_closed"] >= m["zeta_open"] + 0.01,
          f"zeta {m['zeta_open']:.4f} -> {m['zeta_closed']:.4f}")
    check(f"{m['hz']:.2f} Hz resonant response lower", m["eta_dot_rms"] < s["eta_dot_rms"],
          f"{s['eta_dot_rms']:.4g} -> {m['eta_dot_rms']:.4g}")
check("5.58 Hz at zeta >= 0.08 on the truth", mid["modes"][0]["zeta_closed"] >= 0.08,
      f"{mid['modes'][0]['zeta_closed']:.4f}")
sys.exit(0 if passed() else 1)
PY
