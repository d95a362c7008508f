#!/usr/bin/env bash
# HIL test driver (ctest label hil).
#   run_hil.sh uml|native BIN_DIR WORK_DIR
# 1. gains: `midaas model export` of the reference aircraft, `midaas synth` on it (host);
#    MIDAAS_HIL_SECONDS (default 8) per flight, MIDAAS_HIL_CLOCK lockstep|realtime;
# 2. the flights of hil_flights.sh over vcan0 + DDS on lo: inside the UML guest (tools/uml-run),
#    or natively where `ip link add type vcan` works (exit 77 = skipped otherwise);
#    and the adaptation flight (the flight computer's own adaptation thread from SAS only, its
#    status on DDS heard by `midaas status`);
# 3. check_hil.py asserts on the summaries, telemetry, run log, status and the candump capture.
set -euo pipefail
mode=$1 bin=$2 work=$3
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
rm -rf "$work" && mkdir -p "$work"
if [ "$mode" = native ] && ! "$root/tools/vcan-native" --up; then
  echo "SKIPPED: this kernel cannot create a vcan interface (no AF_CAN/vcan); the UML variant fcs_hil_uml covers it"
  exit 77
fi
"$bin/midaas" model export --aircraft fa18c --config full-stores --out "$work/model.mat" >/dev/null
# The adaptation flight's nominal library: full stores at 25,000 ft M 0.6 and 5,000 ft M 0.85
# (the truth, 10,000 ft M 0.7, lies between them and is not in it).
mkdir -p "$work/adapt"
for condition in low-q high-q; do
  "$bin/midaas" model export --aircraft fa18c --config full-stores --condition $condition \
    --out "$work/adapt/full-stores-$condition.mat" >/dev/null
done
echo '{"nominal_models": ["full-stores-low-q.mat", "full-stores-high-q.mat"]}' \
  >"$work/adapt/adaptation.json"
# The stores-release flight's library: both stores configurations at those two conditions.
mkdir -p "$work/release"
for config in full-stores asymmetric-store; do
  for condition in low-q high-q; do
    "$bin/midaas" model export --aircraft fa18c --config $config --condition $condition \
      --out "$work/release/$config-$condition.mat" >/dev/null
  done
done
echo '{"nominal_models": ["full-stores-low-q.mat", "full-stores-high-q.mat",
  "asymmetric-store-low-q.mat", "asymmetric-store-high-q.mat"]}' >"$work/release/adaptation.json"
# The default set (exit 0: goals met, 5: a safe set short of a goal). No safe set: the other
# flights still run, and check_hil.py fails the missing MIDAAS flight.
gains=$work/G.mat
rc=0
"$bin/midaas" synth --model "$work/model.mat" --out "$gains" >"$work/synth.log" 2>&1 || rc=$?
if { [ "$rc" -ne 0 ] && [ "$rc" -ne 5 ]; } || [ ! -f "$gains" ]; then
  tail -n 3 "$work/synth.log"
  echo "midaas synth wrote no valid gain file: no MIDAAS flight (check_hil.py fails it)"
  gains=none
fi
secs=${MIDAAS_HIL_SECONDS:-8}
if [ "$mode" = uml ]; then
  # 768M: with the adaptation thread midaas-fcs locks ~270 MB (mlockall: every thread stack,
  # OpenBLAS buffer and cycle workspace resident); the default 384M guest kills it. The nine
  # flights take ~5 min in the guest on an idle host (288 s on 2026-12-21), twice that with a
  # build beside them.
  "$root/tools/uml-run" --mem 768M --timeout 900 -- "$here/hil_flights.sh" "$bin" "$work" "$gains" "$secs"
else
  "$here/hil_flights.sh" "$bin" "$work" "$gains" "$secs"
fi
python3 "$here/check_hil.py" "$work" "$root/hal/can/midaas.dbc"
