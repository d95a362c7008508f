#!/usr/bin/env bash
# The HIL flights, run where vcan0 exists (inside the UML guest, or natively): midaas-plant and
# midaas-fcs as two processes over vcan0 (CAN, actuators) and DDS on lo (sensors, pilot), at
# 250 Hz. Writes each flight's summaries, telemetry and a candump capture into OUT.
#   hil_flights.sh BIN_DIR OUT_DIR GAINS.mat|none [SECONDS] [FLIGHT...]
# With gains "none" (no valid MIDAAS gain file yet) the MIDAAS flight is left out and the fault
# flights fly SAS only. FLIGHT: sas midaas frozen unplug busoff adapt adapt_frozen bad_sensor
# release (default: all that apply; adapt when OUT_DIR/adapt/adaptation.json exists: the flight
# computer's adaptation thread from SAS only, MIDAAS_HIL_ADAPT_SECONDS (default 40: one window,
# then the cycle, which the guest computes in ~7 s of wall time while the lockstep flight runs
# on), its DDS status heard by `midaas status` as a ground station would; adapt_frozen with the
# same config (issue 12's scenario 3): pitch tracking only, the aileron frozen at 26 s, after the
# first window, as a roll doublet moves it (the excitation may have paused by then), 34 s (the
# thread designs again without it; with the aileron frozen nothing holds the bank: flown with the
# roll task as well it drifted past the plant's 1.2 rad bound 6.6 s after the freeze); bad_sensor
# (scenario 5): the left wing-tip accelerometer reads NaN from 10 s, inside the first window, for
# 25 s (no set is built on it); scenario (only when named): an adaptation scenario that
# tools/hil_scenario.py prepared in OUT_DIR/scenario (plant_flags, fcs_flags, seconds, the
# library and the adaptation config); release when OUT_DIR/release/adaptation.json exists: the
# same from SAS only, the stores released at 45 s (full stores -> asymmetric store)
# with the release discrete as an operator request at 45 s, MIDAAS_HIL_RELEASE_SECONDS (default
# 90: two windows after the release and the cycle's second)).
# MIDAAS_HIL_CLOCK=lockstep (default): the plant steps when the command for its frame is on the
#   bus: 250 Hz of simulated time, whatever the guest's speed (in the UML guest a syscall costs
#   ~0.2 ms on a loaded host, ~20 per frame between the two processes);
# MIDAAS_HIL_CLOCK=realtime: both processes on CLOCK_MONOTONIC at 250 Hz, SCHED_FIFO where
#   permitted (MIDAAS_HIL_RT=0 turns that off).
set -uo pipefail
bin=$1 out=$2 gains=$3 secs=${4:-12}
shift $(($# < 4 ? $# : 4))
flights=("$@")
mkdir -p "$out"
export CYCLONEDDS_URI=""  # the --dds-loopback flag gives both processes the loopback-only config
clock=${MIDAAS_HIL_CLOCK:-lockstep}
ncpu=$(nproc)
rt_plant="" rt_fcs="" fcs_rt_flags="--allow-non-rt --cpu -1"
if [ "$clock" = lockstep ]; then
  plant_clock="--mode lockstep" fcs_clock="--lockstep" plant_extra=0
else
  # The plant runs 3 s longer than the flight computer (its start in the guest takes seconds).
  plant_clock="--mode realtime --pilot-every 5" fcs_clock="" plant_extra=3
  # The plant and the flight computer's DDS threads under SCHED_FIFO below the loop thread
  # (loop.priority 80); the loop is unpinned on a single CPU.
  if [ "${MIDAAS_HIL_RT:-1}" = 1 ] && chrt -f 1 true 2>/dev/null; then
    rt_plant="chrt -f 70" rt_fcs="chrt -f 60"
    fcs_rt_flags=$([ "$ncpu" -gt 1 ] && echo "--cpu 1" || echo "--cpu -1")
  fi
fi

# One flight: NAME, extra plant flags, extra fcs flags, an optional injector run mid-flight, and
# its length (default: SECONDS).
fly() {
  local name=$1 plant_flags=$2 fcs_flags=$3 inject=${4:-} secs=${5:-$secs}
  local dom=$(((RANDOM % 100) + 1))
  local status_pid=
  if [ "$name" = adapt ]; then
    # The ground station listens from before the start (the topic is transient-local anyway).
    "$bin/midaas" status --dds-loopback --dds-domain $dom --count 1 --seconds 600 \
      >"$out/adapt.status.log" 2>&1 &
    status_pid=$!
  fi
  local dump_pid=
  if [ "$name" = "$capture_in" ]; then
    # ~4 s of the bus: candump costs two syscalls a frame (~0.2 ms each in a loaded guest), so
    # it does not ride through the flights that are compared.
    timeout 60 candump -n 4000 -L vcan0 >"$out/candump.log" 2>/dev/null &
    dump_pid=$!
  fi
  # The injector listens before the flight computer starts, so it counts every command frame
  # (its first line says its socket is bound; Python's start takes seconds in the guest).
  if [ -n "$inject" ]; then
    $inject >"$out/$name.inject.log" 2>&1 &
    for _ in $(seq 300); do
      grep -q '^listening' "$out/$name.inject.log" 2>/dev/null && break
      sleep 0.1
    done
  fi
  $rt_plant "$bin/midaas-plant" $plant_clock --duration $((secs + plant_extra)) --dds-loopback \
    --dds-domain $dom --can vcan0 --summary "$out/$name.plant.json" $plant_flags \
    >"$out/$name.plant.log" 2>&1 &
  local plant_pid=$!
  sleep 0.5
  $rt_fcs "$bin/midaas-fcs" $fcs_rt_flags $fcs_clock --duration "$secs" --dds-loopback \
    --dds-domain $dom --can vcan0 --summary "$out/$name.fcs.json" --telemetry "$out/$name.csv" \
    $fcs_flags >"$out/$name.fcs.log" 2>&1 &
  local fcs_pid=$!
  local fcs_rc=0 plant_rc=0
  wait $fcs_pid || fcs_rc=$?
  wait $plant_pid || plant_rc=$?
  if [ -n "$status_pid" ]; then
    # The verdict was published before the flight computer exited: 10 s to hear it.
    for _ in $(seq 100); do
      kill -0 $status_pid 2>/dev/null || break
      sleep 0.1
    done
    kill $status_pid 2>/dev/null
    local status_rc=0
    wait $status_pid || status_rc=$?
    printf '{"status": %d}\n' "$status_rc" >"$out/adapt.status.exit.json"
  fi
  # check_hil.py asserts both are 0.
  printf '{"fcs": %d, "plant": %d}\n' "$fcs_rc" "$plant_rc" >"$out/$name.exit.json"
  [ -n "$dump_pid" ] && kill "$dump_pid" 2>/dev/null
  wait 2>/dev/null
  return 0
}

here=$(cd "$(dirname "$0")" && pwd)
scenarios=$(cd "$here/../../plant_sim/node/scenarios" && pwd)
if [ "$gains" = none ]; then
  g="--sas-only"
  [ ${#flights[@]} -gt 0 ] || flights=(sas frozen unplug busoff)
else
  g="--gains $gains"
  [ ${#flights[@]} -gt 0 ] || flights=(sas midaas frozen unplug busoff)
fi
adapt_config=$out/adapt/adaptation.json
adapt_secs=${MIDAAS_HIL_ADAPT_SECONDS:-40}
adapt_frozen_secs=34 bad_sensor_secs=25
if [ -f "$adapt_config" ] && [ "$#" -eq 0 ]; then
  flights+=(adapt adapt_frozen bad_sensor)
fi
release_config=$out/release/adaptation.json
release_secs=${MIDAAS_HIL_RELEASE_SECONDS:-90}
if [ -f "$release_config" ] && [ "$#" -eq 0 ]; then
  flights+=(release)
fi
# The capture rides on the unplug flight (the outage comes at 5 s), else on the first flight.
capture_in=${flights[0]}
for f in "${flights[@]}"; do [ "$f" = unplug ] && capture_in=unplug; done
printf '{"seconds": %s, "adapt_seconds": %s, "adapt_frozen_seconds": %s, "bad_sensor_seconds": %s, "release_seconds": %s, "gains": "%s", "clock": "%s", "flights": "%s", "capture": "%s"}\n' \
  "$secs" "$adapt_secs" "$adapt_frozen_secs" "$bad_sensor_secs" "$release_secs" "$gains" "$clock" \
  "${flights[*]}" "$capture_in" >"$out/flights.json"
for f in "${flights[@]}"; do
  case $f in
    sas) fly sas "" "--sas-only" ;;
    midaas) fly midaas "" "--gains $gains" ;;
    frozen) fly frozen "--freeze aileron:5.0 --scenario $scenarios/tracking_task_surface_exercise.json" "$g" ;;
    unplug) fly unplug "--unplug rudder:5.0" "$g" ;;
    busoff) fly busoff "" "$g" "python3 $here/can_inject.py vcan0 250 5.0 2.0" ;;
    adapt | adapt_frozen | bad_sensor)
      case $f in
        adapt) fault="" length=$adapt_secs ;;
        adapt_frozen)
          fault="--freeze aileron:26 --scenario $scenarios/pitch_tracking_task.json"
          length=$adapt_frozen_secs
          ;;
        bad_sensor) fault="--sensor-nan wingtip_l_az:10" length=$bad_sensor_secs ;;
      esac
      fly "$f" "$fault" "--adapt $adapt_config --adapt-log $out/$f.jsonl --adapt-cpu -1" \
        "" "$length"
      ;;
    scenario)
      d=$out/scenario
      if [ ! -f "$d/plant_flags" ] || [ ! -f "$d/fcs_flags" ] || [ ! -f "$d/seconds" ]; then
        echo "scenario: $d holds no prepared scenario (tools/hil_scenario.py prepares it)"
        exit 2
      fi
      fly scenario "$(cat "$d/plant_flags")" \
        "--adapt $d/adaptation.json --adapt-log $out/scenario.jsonl --adapt-cpu -1 $(cat "$d/fcs_flags")" \
        "" "$(cat "$d/seconds")"
      ;;
    release)
      fly release "--stores-change asymmetric-store:45" \
        "--adapt $release_config --adapt-log $out/release.jsonl --adapt-cpu -1 --adapt-request-at 45" \
        "" "$release_secs"
      ;;
    *)
      echo "unknown flight $f"
      exit 2
      ;;
  esac
done
echo "flights done"
