#!/usr/bin/env bash
# The adaptive path end to end, through the command line: 20 s of the identification flight
# (`midaas sim`), a 30-state model identified from it (`midaas identify`), MIDAAS gains for the
# 5.58 and 8.01 Hz modes synthesised on that model with the blends keeping out the rigid-body
# output directions of the sensor positions and the gust feed-through (`--rigid-outputs` and
# `--disturbances` from the model export: an identified model knows neither; the default
# acceptance and the closed-loop stability on the export, `--check-on`, must pass, or no gain
# file is written), then flown in the tracking task's
# turbulence (`midaas fly`, lockstep) against SAS only: stable, rigid tracking within 5 %, the
# 5.58 Hz response lower, and both modes at zeta >= 0.08 on the truth model with these gains.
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
"$midaas" synth --model id.mat --modes 5.6,8.0 --rigid-outputs nominal.json \
  --disturbances nominal.json --check-on nominal.json --out G.mat >synth.log
grep -q "kept out of every blend (L Dw = 0): gust_u_m_s gust_v_m_s gust_w_m_s" synth.log
grep -q "rigid-body output directions kept out of every blend (L R = 0): 12 from" synth.log
grep -q "validation: all .* checks passed" synth.log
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
flies_like_sas_and_damps(sas, mid)
for m in mid["modes"]:
    check(f"{m['hz']:.2f} Hz damped on the truth", m["zeta_closed"] >= 0.08,
          f"zeta {m['zeta_open']:.4f} -> {m['zeta_closed']:.4f}")
sys.exit(0 if passed() else 1)
PY
