#!/usr/bin/env bash
# midaas-fcs refuses to fly when it cannot get a real-time setting, and names the one refused:
# SCHED_FIFO (RLIMIT_RTPRIO 0), the CPU pin (a core that does not exist), mlockall
# (RLIMIT_MEMLOCK 0). With --allow-non-rt or loop.allow_non_rt it prints each refusal and goes on
# to open the bus (a nonexistent CAN interface here, so every host stops at the same place; the
# flight itself is fcs_flies_with_allow_non_rt_uml).
#   [MIDAAS_EMULATOR=qemu-aarch64] fcs_rt_refusal.sh MIDAAS_FCS OUT_DIR
set -euo pipefail
fcs=$1 out=$2
mkdir -p "$out"
can=midaas_nocan0
read -ra emulator <<<"${MIDAAS_EMULATOR:-}"
fly=("${emulator[@]}" "$fcs" --can "$can" --dds-loopback --duration 0.1
  --telemetry "$out/telemetry.csv")

# Root ignores RLIMIT_RTPRIO and RLIMIT_MEMLOCK through CAP_SYS_NICE and CAP_IPC_LOCK: drop them
# (from the bounding and inheritable sets, so that the exec'd program does not get them back).
drop_caps() {
  local caps=$1
  shift
  if [ "$(id -u)" -eq 0 ]; then
    setpriv --inh-caps="$caps" --bounding-set="$caps" -- "$@"
  else
    "$@"
  fi
}

failures=0
# run NAME EXPECTED_STATUS command...: stdout + stderr in OUT/NAME.log, the status checked.
run() {
  local name=$1 want=$2
  shift 2
  local status=0
  "$@" >"$out/$name.log" 2>&1 || status=$?
  if [ "$status" -ne "$want" ]; then
    echo "FAIL $name: exit $status, expected $want"
    sed 's/^/  | /' "$out/$name.log"
    failures=$((failures + 1))
    return 1
  fi
}
# expect NAME has|lacks TEXT: what OUT/NAME.log must (not) contain.
expect() {
  local name=$1 want=$2 text=$3 got=lacks
  grep -qF -- "$text" "$out/$name.log" && got=has
  [ "$got" = "$want" ] && return 0
  echo "FAIL $name: output $got \"$text\""
  sed 's/^/  | /' "$out/$name.log"
  failures=$((failures + 1))
  return 1
}

# SCHED_FIFO refused.
if run fifo 2 drop_caps -sys_nice prlimit --rtprio=0:0 -- "${fly[@]}" --cpu -1; then
  expect fifo has "refusing to fly without its real-time settings" &&
    expect fifo has "sched_setscheduler(SCHED_FIFO, 80): Operation not permitted" &&
    expect fifo has "loop.priority" && expect fifo has "--allow-non-rt" &&
    expect fifo lacks "$can" &&
    echo "ok fifo: $(tail -n 1 "$out/fifo.log")"
fi

# The CPU pin refused.
if run affinity 2 "${fly[@]}" --cpu 1023; then
  expect affinity has "sched_setaffinity(cpu 1023): Invalid argument" &&
    expect affinity has "loop.cpu" && expect affinity lacks "$can" && echo "ok affinity"
fi

# mlockall refused; needs SCHED_FIFO 80 granted, so that the refusal is the memory lock's.
if [ "$(id -u)" -eq 0 ] && chrt -f 80 true 2>/dev/null; then
  if run memlock 2 drop_caps -ipc_lock prlimit --memlock=0:0 -- "${fly[@]}" --cpu -1; then
    expect memlock has "mlockall(MCL_CURRENT|MCL_FUTURE)" &&
      expect memlock has "RLIMIT_MEMLOCK 0 KiB" && expect memlock lacks "$can" && echo "ok memlock"
  fi
else
  echo "memlock case not run: needs root with SCHED_FIFO 80 available (chrt -f 80 true failed)"
fi

# The overrides: every refusal is printed and midaas-fcs goes on to open the bus.
no_rt=(drop_caps -sys_nice,-ipc_lock prlimit --rtprio=0:0 --memlock=0:0 --)
echo '{"loop": {"allow_non_rt": true}}' >"$out/allow_non_rt.json"
for how in flag config; do
  if [ "$how" = flag ]; then
    args=(--allow-non-rt)
  else
    args=(--config "$out/allow_non_rt.json")
  fi
  if run "override_$how" 2 "${no_rt[@]}" "${fly[@]}" --cpu 1023 "${args[@]}"; then
    expect "override_$how" has "continuing (allow_non_rt): sched_setaffinity(cpu 1023)" &&
      expect "override_$how" has "continuing (allow_non_rt): sched_setscheduler(SCHED_FIFO, 80)" &&
      expect "override_$how" has "continuing (allow_non_rt): mlockall" &&
      expect "override_$how" lacks "refusing to fly" && expect "override_$how" has "$can" &&
      echo "ok override by $how"
  fi
done

[ "$failures" -eq 0 ] || { echo "$failures check(s) failed"; exit 1; }
echo "all checks passed"
