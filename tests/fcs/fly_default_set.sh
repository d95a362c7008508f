#!/usr/bin/env bash
# The default gain set flown (issue 11's flight metric): `midaas synth` with its defaults on the
# exported aircraft (gusts, moderate-turbulence filter, sensor noise and actuators declared) gives
# the best damping inside the safety envelope and writes the set (exit 0, or 5 when a goal is
# missed); `midaas fly` (lockstep, the tracking task's light turbulence) flies it against SAS only:
# stable, each mode at zeta >= 0.10 on the truth with its modal-velocity RMS >= 40 % lower (the
# accelerometers band-passed to +/- 15 % around it printed beside it), rigid tracking within 5 %,
# no surface at its limits more often than with SAS only.
#   fly_default_set.sh MIDAAS_BIN WORK_DIR
set -euo pipefail
midaas=$1 work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work" && mkdir -p "$work"
cd "$work"
"$midaas" model export --aircraft fa18c --config full-stores --out ac.mat >/dev/null
rc=0
"$midaas" synth --model ac.mat --out G.mat >synth.log || rc=$?
if [ "$rc" -ne 0 ] && [ "$rc" -ne 5 ]; then
  echo "FAIL: midaas synth exited $rc (0: goals met, 5: safe set short of a goal)" >&2
  cat synth.log >&2
  exit 1
fi
grep -q "safety envelope: all .* checks passed" synth.log
secs=10
"$midaas" fly --gains none --modes-of G.mat --seconds $secs --out sas.csv --summary sas.json \
  >/dev/null
"$midaas" fly --gains G.mat --seconds $secs --out midaas.csv --summary midaas.json >midaas.log
/usr/bin/python3 - "$here" <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
from fly_checks import flies_like_sas_and_damps, load, passed
sas, mid = load("sas.json", "midaas.json")
flies_like_sas_and_damps(sas, mid, "sas.csv", "midaas.csv")
sys.exit(0 if passed() else 1)
PY
