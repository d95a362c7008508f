#!/usr/bin/env bash
# MIDAAS gains flown in turbulence (`midaas fly`, lockstep, the tracking task's 0.5 m/s gusts).
# - The default three-mode set designed on the exported model stripped of its gust inputs: the
#   9.80 Hz blend passes the vertical gust straight to the stabilator (~0.85 rad per m/s) and the
#   flight is judged unstable within a second; the same set in calm air flies (so it is the gusts).
# - With the gusts declared, the synthesis keeps them out of the blends (L Dw = 0) and 9.80 Hz is
#   unreachable (adapt/synthesis/README.md): it gives no unsafe set. The set it does give, the two
#   antisymmetric problem modes, flies stably in turbulence, tracks as the SAS-only flight does
#   (within 5 %) and damps the 5.58 Hz response. (Those two blends pass little gust anyway,
#   relative G Dw ~8e-5 when designed without the gusts: the flight alone does not tell them
#   apart; the synthesis tests check G Dw = 0.)
#   fly_midaas_turbulence.sh MIDAAS_BIN TRACKING_SCENARIO WORK_DIR
# This test flies gains, it does not judge them: its synthesis config admits the spill-over and
# the aileron gain margins (5.98 dB, 4.92 dB) the acceptance rejects, so that `midaas fly`
# accepts the files.
set -euo pipefail
midaas=$1 scenario=$2 work=$3
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work" && mkdir -p "$work"
cd "$work"
cat >flight_test.json <<'EOF'
{"validation": {"spillover_tolerance": 0.05, "gain_margin_db": 4.5}}
EOF
"$midaas" model export --aircraft fa18c --config full-stores --out ac.json >/dev/null 2>&1
/usr/bin/python3 - "$scenario" <<'EOF'
import json, sys
j = json.load(open("ac.json"))
for k in ("Bw", "Dw", "disturbance_names"):
    del j[k]
json.dump(j, open("ac_no_gusts.json", "w"))
calm = json.load(open(sys.argv[1]))
calm["turbulence"]["sigma_m_s"] = 0.0
json.dump(calm, open("calm.json", "w"))
EOF
secs=10
"$midaas" synth --model ac.json --modes 5.6,8.0 --config flight_test.json --out G.mat >synth.log
"$midaas" synth --model ac_no_gusts.json --config flight_test.json --out G_no_gusts.mat \
  >synth_no_gusts.log
grep -q "kept out of every blend" synth.log
if grep -q "kept out of every blend" synth_no_gusts.log; then
  echo "FAIL: the model without gust inputs reported disturbances" >&2
  exit 1
fi
"$midaas" fly --gains none --modes-of G.mat --seconds $secs --summary sas.json >/dev/null
"$midaas" fly --gains G.mat --seconds $secs --summary midaas.json >midaas.log
rc=0
"$midaas" fly --gains G_no_gusts.mat --seconds $secs --summary no_gusts.json >no_gusts.log || rc=$?
"$midaas" fly --gains G_no_gusts.mat --scenario calm.json --seconds $secs --summary calm.json.out \
  >calm.log
/usr/bin/python3 - "$rc" "$here" <<'EOF'
import sys
sys.path.insert(0, sys.argv[2])
from fly_checks import check, flies_like_sas_and_damps, load, passed
sas, mid, bad, calm = load("sas.json", "midaas.json", "no_gusts.json", "calm.json.out")
flies_like_sas_and_damps(sas, mid)
check("gust feed-through left in: judged unstable", not bad["stable"] and int(sys.argv[1]) == 4,
      bad["verdict"] or "stable")
check("the same gains in calm air: stable", calm["stable"], calm["verdict"] or "stable")
sys.exit(0 if passed() else 1)
EOF
