#!/usr/bin/env bash
# The HIL flights, run where vcan0 exists (inside the UML guest, or natively): midaas-plant and
# midaas-fcs as two processes over vcan0 (CAN, actuators) and DDS on lo (sensors, pilot), real
# time at 250 Hz. Writes each flight's summaries and a candump capture into OUT.
#   hil_flights.sh BIN_DIR OUT_DIR GAINS.mat|none [SECONDS] [FLIGHT...]
# With gains "none" (no valid MIDAAS gain file yet) the MIDAAS flight is left out and the fault
# flights fly SAS only. FLIGHT: sas midaas frozen unplug busoff (default: all that apply).
set -uo pipefail
bin=$1 out=$2 gains=$3 secs=${4:-12}
shift $(( $# < 4 ? $# : 4 ))
flights=("$@")
mkdir -p "$out"
export CYCLONEDDS_URI=""
# Real time where the kernel allows it (the guest runs as root, one CPU): the plant and the
# flight computer's DDS threads under SCHED_FIFO below the loop thread (loop.priority 80), the
# loop unpinned when there is a single CPU. Elsewhere (no permission) fall back to non-RT.
ncpu=$(nproc)
if chrt -f 1 true 2>/dev/null; then
  rt_plant="chrt -f 70" rt_fcs="chrt -f 60"
  fcs_rt_flags=$([ "$ncpu" -gt 1 ] && echo "--cpu 1" || echo "--cpu -1")
else
  rt_plant="" rt_fcs="" fcs_rt_flags="--allow-non-rt"
fi  # the --dds-loopback flag gives both processes the loopback-only config

# One flight: NAME, extra plant flags, extra fcs flags, and an optional injector run mid-flight.
fly() {
  local name=$1 plant_flags=$2 fcs_flags=$3 inject=${4:-}
  local dom=$(( (RANDOM % 100) + 1 ))
  $rt_plant "$bin/midaas-plant" --mode realtime --duration $((secs + 1)) --dds-loopback --dds-domain $dom \
    --can vcan0 --summary "$out/$name.plant.json" $plant_flags >"$out/$name.plant.log" 2>&1 &
  local plant_pid=$!
  local dump_pid=
  if [ "$name" = sas ]; then
    candump -L vcan0 >"$out/candump.log" 2>/dev/null &
    dump_pid=$!
  fi
  sleep 0.5
  $rt_fcs "$bin/midaas-fcs" $fcs_rt_flags --duration "$secs" --dds-loopback --dds-domain $dom \
    --can vcan0 --summary "$out/$name.fcs.json" --telemetry "$out/$name.csv" $fcs_flags \
    >"$out/$name.fcs.log" 2>&1 &
  local fcs_pid=$!
  if [ -n "$inject" ]; then
    $inject &
  fi
  wait $fcs_pid; echo "fcs exit $?" >>"$out/$name.fcs.log"
  wait $plant_pid; echo "plant exit $?" >>"$out/$name.plant.log"
  [ -n "$dump_pid" ] && kill "$dump_pid" 2>/dev/null
  wait 2>/dev/null
  return 0
}

here=$(cd "$(dirname "$0")" && pwd)
if [ "$gains" = none ]; then
  g="--sas-only"
  [ ${#flights[@]} -gt 0 ] || flights=(sas frozen unplug busoff)
else
  g="--gains $gains"
  [ ${#flights[@]} -gt 0 ] || flights=(sas midaas frozen unplug busoff)
fi
echo "{\"seconds\": $secs, \"gains\": \"$gains\", \"flights\": \"${flights[*]}\"}" >"$out/flights.json"
for f in "${flights[@]}"; do
  case $f in
    sas) fly sas "" "--sas-only" ;;
    midaas) fly midaas "" "--gains $gains" ;;
    frozen) fly frozen "--freeze aileron:5.0" "$g" ;;
    unplug) fly unplug "--unplug rudder:5.0" "$g" ;;
    busoff) fly busoff "" "$g" "python3 $here/can_inject.py vcan0 busoff 5.0 restart 7.0" ;;
    *) echo "unknown flight $f"; exit 2 ;;
  esac
done
echo "flights done"
