#!/usr/bin/env bash
# With --allow-non-rt, midaas-fcs flies without any of its real-time settings (RLIMIT_RTPRIO 0,
# RLIMIT_MEMLOCK 0, no CAP_SYS_NICE / CAP_IPC_LOCK): it prints each refusal, flies its duration
# on vcan0 and exits 0. Needs a CAN interface: run inside the guest (tools/uml-run).
#   fcs_rt_override_flight.sh MIDAAS_FCS OUT_DIR
set -euo pipefail
fcs=$1 out=$2
mkdir -p "$out"
log="$out/override_flight.log"
status=0
prlimit --rtprio=0:0 --memlock=0:0 -- \
  setpriv --inh-caps=-sys_nice,-ipc_lock --bounding-set=-sys_nice,-ipc_lock -- \
  "$fcs" --allow-non-rt --can vcan0 --dds-loopback --duration 0.5 --telemetry "$out/telemetry.csv" \
  --summary "$out/summary.json" >"$log" 2>&1 || status=$?
cat "$log"
fail() {
  echo "FAIL: $1"
  exit 1
}
[ "$status" -eq 0 ] || fail "midaas-fcs exited $status"
grep -qF "continuing (allow_non_rt): sched_setscheduler(SCHED_FIFO, 80)" "$log" ||
  fail "no warning for the refused SCHED_FIFO"
grep -qF "continuing (allow_non_rt): mlockall" "$log" || fail "no warning for the refused mlockall"
steps=$(sed -n 's/^ *"steps": \([0-9]*\).*/\1/p' "$out/summary.json")
missed=$(sed -n 's/^ *"missed_periods": \([0-9]*\).*/\1/p' "$out/summary.json")
# 0.5 s at 250 Hz: every period is either stepped or counted as missed.
[ "$((steps + missed))" -ge 120 ] || fail "flew $steps steps + $missed missed, expected 125"
[ "$steps" -gt 0 ] || fail "flew no step"
echo "ok: flew $steps steps ($missed missed periods) without real-time settings"
