#!/usr/bin/env bash
# Lockstep flight through the real loop and plant (`midaas fly`), SAS only: judged stable
# (exit 0) and repeatable bit for bit (two runs, identical telemetry CSV).
#   fly_repeatable.sh MIDAAS_BIN WORK_DIR
set -euo pipefail
midaas=$1 work=$2
mkdir -p "$work"
"$midaas" fly --seconds 10 --out "$work/a.csv" --summary "$work/a.json"
"$midaas" fly --seconds 10 --out "$work/b.csv" >/dev/null
cmp "$work/a.csv" "$work/b.csv"
echo "repeatable: $(wc -l <"$work/a.csv") telemetry rows identical"
