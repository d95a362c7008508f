#!/usr/bin/env python3
"""Assertions of the HIL test on the outputs of hil_flights.sh:
  check_hil.py WORK_DIR DBC_FILE
Prints one line per check and 'N passed, N failed'; exit 1 on any failure."""
import csv
import json
import os
import re
import sys

work, dbc_path = sys.argv[1], sys.argv[2]
here = os.path.dirname(os.path.abspath(__file__))
results = []


def check(name, ok, detail=""):
    results.append(ok)
    print(f"{'PASS' if ok else 'FAIL'} {name}: {detail}", flush=True)


def load(name):
    try:
        with open(f"{work}/{name}") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        check(f"{name} readable", False, str(e))
        return None


def telemetry(name):
    with open(f"{work}/{name}.csv") as f:
        return list(csv.DictReader(f))


plan = load("flights.json") or {"seconds": 12, "flights": "", "gains": "none"}
flights = plan["flights"].split()
seconds = plan["seconds"]
plant = {n: load(f"{n}.plant.json") for n in flights}
fcs = {n: load(f"{n}.fcs.json") for n in flights}
for n in ["sas", "midaas", "frozen", "unplug", "busoff", "adapt", "adapt_frozen", "bad_sensor",
          "release"]:
    plant.setdefault(n, None)
    fcs.setdefault(n, None)
print(f"HIL flights ({plan.get('clock', 'realtime')} clock, {seconds} s each, gains "
      f"{plan['gains']}): {' '.join(flights)}")
# The export has a safe default set (midaas synth exits 0 or 5 on it): without it the MIDAAS
# flight and its checks below would be lost, so its absence fails.
check("midaas synth wrote a valid gain file for the MIDAAS flight", "midaas" in flights,
      f"flights: {' '.join(flights)} (the synth log: {os.path.join(work, 'synth.log')})")

for n in flights:
    status = load(f"{n}.exit.json")
    if status:
        check(f"{n}: both processes exit 0", status["fcs"] == 0 and status["plant"] == 0,
              f"midaas-fcs {status['fcs']}, midaas-plant {status['plant']}")
    if plant[n] and fcs[n]:
        steps = fcs[n]["steps"]
        check(f"{n}: closed loop stable", plant[n]["stable"],
              f"{plant[n]['verdict'] or 'peaks within bounds'}, body rate {plant[n]['max_body_rate']:.3g} rad/s, flex accel {plant[n]['max_flex_accel']:.3g} m/s^2, {steps} fcs steps, "
              f"{fcs[n]['missed_periods']} missed periods")
        secs = plan.get(f"{n}_seconds", seconds)
        check(f"{n}: the loop kept flying", steps >= 0.95 * secs * 250,
              f"{steps} steps of {secs * 250}, plant {plant[n]['frames']} frames, "
              f"{plant[n]['commands']} commands")

if plant["sas"] and plant["midaas"]:
    ts, tm = plant["sas"]["tracking_rms"], plant["midaas"]["tracking_rms"]
    # The resonant response (issue 11): each mode the gain set reaches zeta >= 0.10 for (its own
    # verdict, on the export the plant flies) has its modal-velocity RMS >= 40 % lower.
    gain_set = json.load(open(os.path.join(work, "G.json")))
    hz = plant["sas"]["mode_hz"]
    damped = 0
    for m in gain_set["modes"]:
        if (m["damping_closed"] or 0.0) < 0.10:
            print(f"INFO {m['frequency_hz']:.2f} Hz designed to zeta {m['damping_closed']} "
                  "< 0.10: not judged")
            continue
        damped += 1
        k = min(range(len(hz)), key=lambda i: abs(hz[i] - m["frequency_hz"]))
        v0, v1 = plant["sas"]["mode_velocity_rms"][k], plant["midaas"]["mode_velocity_rms"][k]
        check(f"MIDAAS cuts the {hz[k]:.2f} Hz resonant response >= 40 %", v1 <= 0.6 * v0,
              f"modal velocity RMS {v0:.4g} -> {v1:.4g} ({100 * (1 - v1 / v0):.1f} % less)")
    check("the gain set takes at least one mode to zeta >= 0.10", damped >= 1, f"{damped} modes")
    check("rigid-body tracking error changes <= 5 %", abs(tm - ts) <= 0.05 * ts,
          f"tracking RMS {ts:.4g} -> {tm:.4g} rad/s ({100 * (tm - ts) / ts:+.2f} %)")
    check("gain set adopted", fcs["midaas"]["gain_version"] == 1 and fcs["sas"]["gain_version"] == 0,
          f"versions {fcs['sas']['gain_version']} / {fcs['midaas']['gain_version']}")


def cycles_of(name):
    """The cycle events of a flight's adaptation run log."""
    try:
        with open(f"{work}/{name}.jsonl") as f:
            return [e for e in map(json.loads, f) if e["event"] == "cycle"]
    except (OSError, ValueError) as e:
        check(f"{name}: run log readable", False, str(e))
        return []


def story_of(cycles):
    """Each cycle on one line: trigger, outcome, window, set, the surfaces designed with, reason."""
    return "; ".join(f"cycle {c['cycle']} {c['trigger']}: {c['outcome']} (window to "
                     f"{c['window_end_s']:.1f} s, set {c['version']}, surfaces "
                     f"{'/'.join(s[:3] for s in c['surfaces'])}"
                     f"{', ' + c['reason'][:120] if c['reason'] else ''})" for c in cycles)


def check_flies_last_adopted(name, cycles):
    adopted = [c for c in cycles if c["outcome"] == "adopt"]
    check(f"{name}: the loop flies the last set adopted (SAS only when none)",
          fcs[name]["gain_version"] == (adopted[-1]["version"] if adopted else 0),
          f"loop flies set {fcs[name]['gain_version']}")
    return adopted


# --- the adaptation flight: the flight computer adopts its own set; a ground station hears it -
if fcs["adapt"]:
    cycles = cycles_of("adapt")
    adopted = [c for c in cycles if c["outcome"] == "adopt"]
    check("adapt: a set adopted from the first window; the loop flies the last one adopted",
          bool(adopted) and adopted[0]["window_end_s"] <= 20.5
          and fcs["adapt"]["gain_version"] == adopted[-1]["version"],
          "; ".join(f"cycle {c['cycle']} {c['outcome']} (window to {c['window_end_s']:.1f} s, set "
                    f"{c['version']})" for c in cycles) + f"; loop flies set "
          f"{fcs['adapt']['gain_version']}")
    try:
        with open(f"{work}/adapt.status.log") as f:
            heard = f.read()
        with open(f"{work}/adapt.status.exit.json") as f:
            status_rc = json.load(f)["status"]
    except (OSError, ValueError) as e:
        heard, status_rc = str(e), -1
    first = re.search(r"status 1: (\w+) cycle 1 .*? set (\d+)", heard)
    check("adapt: the ground station heard cycle 1's verdict on DDS, as the run log has it",
          status_rc == 0 and first is not None and cycles
          and first.group(1) == cycles[0]["outcome"] and int(first.group(2)) == cycles[0]["version"],
          heard.strip()[:300] or "nothing heard")


# --- the stores-release flight: the release discrete asks for a window of the new aircraft ----
# What the flight computer does with it over vcan + DDS is asserted; whether the envelope lets a
# set through is the aircraft's and the library's (the lockstep scenario adaptation_stores_release
# asserts the damping on the truth), and is printed.
if fcs["release"]:
    cycles = cycles_of("release")
    after = [c for c in cycles if c["window_end_s"] > 45.0]
    story = story_of(cycles)
    check("release: the plant released the stores (flies the asymmetric store at the end)",
          plant["release"] is not None and plant["release"].get("configuration") == "asymmetric-store",
          str(plant["release"] and plant["release"].get("configuration")))
    # The request's cycle (another trigger, a flagged surface, may come first) runs on a whole
    # window that starts at the ask or later, within two windows of it.
    asked = [c for c in cycles if c["trigger"] == "operator request"]
    check("release: the release discrete at 45 s starts a window at the ask, and its cycle runs on "
          "it", bool(asked) and 45.0 - 0.5 <= asked[0]["window_end_s"] - 20.0
          and asked[0]["window_end_s"] <= 45.0 + 2 * 20.0 + 0.5, story)
    check("release: every cycle adopts a set or says why not",
          bool(cycles) and all(c["outcome"] == "adopt" or c["reason"] for c in cycles), story)
    adopted = check_flies_last_adopted("release", cycles)
    print(f"release: {len(adopted)} of {len(cycles)} cycles adopted a set, "
          f"{sum(c['outcome'] == 'adopt' for c in after)} of {len(after)} after the release")


# --- the candump capture decodes with the .dbc -------------------------------------------------
def parse_dbc(path):
    msgs = {}
    cur = None
    for line in open(path):
        m = re.match(r"BO_ (\d+) (\w+): (\d+) (\w+)", line)
        if m:
            cur = {"name": m.group(2), "dlc": int(m.group(3)), "signals": {}}
            msgs[int(m.group(1))] = cur
            continue
        m = re.match(r"\s+SG_ (\w+) : (\d+)\|(\d+)@1([+-]) \(([^,]+),([^)]+)\) \[([^|]+)\|([^\]]+)\]", line)
        if m and cur is not None:
            cur["signals"][m.group(1)] = (int(m.group(2)), int(m.group(3)), m.group(4) == "-",
                                          float(m.group(5)), float(m.group(6)),
                                          float(m.group(7)), float(m.group(8)))
    return msgs


def signal(data, start, length, signed, scale, offset):
    raw = (int.from_bytes(data, "little") >> start) & ((1 << length) - 1)
    if signed and raw & (1 << (length - 1)):
        raw -= 1 << length
    return raw * scale + offset


def crc8h2f(data):
    crc = 0xFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x2F) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


dbc = parse_dbc(dbc_path)
frames = 0
unknown = bad_dlc = out_of_range = bad_crc = 0
per_id = {}
try:
    lines = open(f"{work}/candump.log").read().splitlines()
except OSError:
    lines = []
for line in lines:
    m = re.match(r"\(([\d.]+)\) (\S+) ([0-9A-Fa-f]+)#([0-9A-Fa-f]*)", line)
    if not m:
        continue
    can_id, data = int(m.group(3), 16), bytes.fromhex(m.group(4))
    if can_id & 0x20000000:
        continue  # error frames are not profile frames
    frames += 1
    per_id[can_id] = per_id.get(can_id, 0) + 1
    msg = dbc.get(can_id)
    if msg is None:
        unknown += 1
        continue
    if len(data) != msg["dlc"]:
        bad_dlc += 1
        continue
    if crc8h2f(bytes([can_id & 0xFF, can_id >> 8]) + data[:7]) != data[7]:
        bad_crc += 1
    for sig, (start, length, signed, scale, offset, lo, hi) in msg["signals"].items():
        v = signal(data, start, length, signed, scale, offset)
        if not (lo - 1e-9 <= v <= hi + 1e-9):
            out_of_range += 1
check("candump capture holds the profile frames", frames > 1000 and 0x100 in per_id
      and all(i in per_id for i in (0x181, 0x182, 0x183)),
      f"{frames} frames, ids " + ", ".join(f"0x{i:03x}:{c}" for i, c in sorted(per_id.items())))
check("every frame decodes with the .dbc", unknown == 0 and bad_dlc == 0 and out_of_range == 0,
      f"unknown id {unknown}, wrong DLC {bad_dlc}, signal out of range {out_of_range}")
check("every frame's CRC8H2F matches", bad_crc == 0, f"{bad_crc} bad of {frames}")


# --- faults ------------------------------------------------------------------------------------
def first_flag(rows, column, bit):
    for r in rows:
        if int(r[column]) & bit:
            return float(r["t_s"])
    return None


def fcs_setting(section, key):
    """A setting of the config midaas-fcs flies with (fcs.json, // comments allowed)."""
    with open(f"{here}/../../fcs/config/fcs.json") as f:
        return json.loads(re.sub(r"//[^\n]*", "", f.read()))[section][key]


def freeze_time(plant_summary, at):
    return plant_summary["t0_monotonic_ns"] * 1e-9 + at


# No surface fails in these flights: any surface flag there is a false alarm (a healthy aileron
# moving at its rate limit was latched frozen, once, before the monitor allowed a frame a step
# late; a lockstep flight's feedback timeout runs on the stepped clock, so host stalls raise none).
for n in ("sas", "midaas", "adapt", "bad_sensor", "release"):
    if fcs[n]:
        rows = telemetry(n)
        flagged = {c: first_flag(rows, c, 0xFF) for c in ("flags_stab", "flags_ail", "flags_rud")}
        check(f"{n}: no healthy surface flagged", all(t is None for t in flagged.values()),
              ", ".join(f"{c[6:]} at {t:.3f} s" for c, t in flagged.items() if t is not None))
# Lockstep flights are repeatable only when every step had its frame's stick.
if plan.get("clock", "realtime") == "lockstep":
    for n in flights:
        if fcs[n]:
            late = fcs[n].get("lockstep_pilot_late")
            check(f"{n}: every lockstep step flew its frame's stick", late == 0,
                  f"{late} steps without it")


def check_frozen_aileron(name, at, within_s):
    """The aileron frozen at `at` s: flagged after the freeze within `within_s`, nothing else."""
    rows = telemetry(name)
    t_flag = first_flag(rows, "flags_ail", 1)
    t_freeze = freeze_time(plant[name], at)
    # Not before the freeze: a flag raised earlier is a false alarm, not a detection.
    ok = t_flag is not None and t_freeze < t_flag <= t_freeze + within_s
    check(f"{name}: frozen aileron detected after the freeze, within {1000 * within_s:.0f} ms", ok,
          "not detected" if t_flag is None else f"{1000 * (t_flag - t_freeze):.1f} ms after the freeze")
    others = first_flag(rows, "flags_stab", 0xFF) is None and first_flag(rows, "flags_rud", 0xFF) is None
    check(f"{name}: only the frozen surface is flagged", others, "")
    return t_flag


if plant["frozen"] and fcs["frozen"]:
    check_frozen_aileron("frozen", 5.0, 0.1)  # a roll doublet moves it: measured 36-44 ms

if plant["unplug"] and fcs["unplug"]:
    rows = telemetry("unplug")
    t_flag = first_flag(rows, "flags_rud", 2)
    t_out = freeze_time(plant["unplug"], 5.0)
    # Not before the feedback timeout has run out since the ECU's last answer (earlier is a false
    # alarm), which is for a frame up to one loop period before the outage (measured: 48 and 52 ms
    # after it in two runs); at most 50 ms plus one period after the timeout.
    timeout_s = fcs_setting("health", "feedback_timeout_s")
    period_s = fcs_setting("loop", "period_s")
    earliest, latest = t_out + timeout_s - period_s, t_out + timeout_s + 0.05 + period_s
    check("unplugged rudder ECU detected (feedback timeout) no sooner than the timeout allows and "
          "<= 54 ms after it, reported",
          t_flag is not None and earliest <= t_flag <= latest
          and fcs["unplug"]["surfaces"][2]["flagged"],
          "not detected" if t_flag is None else f"{1000 * (t_flag - t_out):.1f} ms after the outage")

if fcs["busoff"]:
    bus = fcs["busoff"]["bus"]
    rows = telemetry("busoff")
    t_off = first_flag(rows, "flags_stab", 8)
    try:
        with open(f"{work}/busoff.inject.log") as f:
            injector = " / ".join(f.read().split("\n")).strip(" /")
    except OSError as e:
        injector = str(e)
    # The injector sends bus-off after the number of command frames its log states (250 Hz).
    due = re.search(r"bus-off after (\d+) command frames", injector)
    t_due = int(due.group(1)) / 250 if due else None
    check("bus-off detected and reported within 100 ms",
          bus["bus_off_events"] >= 1 and t_off is not None and t_due is not None
          and t_due <= t_off <= t_due + 0.1,
          f"bus-off events {bus['bus_off_events']}, error frames {bus['error_frames']}, "
          f"commands suppressed {bus['tx_suppressed']}, flagged at "
          f"{'never' if t_off is None else f'{t_off:.3f} s'} (injector: {injector})")
    check("bus recovers after the restart", bus["restarts"] >= 1 and bus["state"] == "error-active",
          f"restarts {bus['restarts']}, final state {bus['state']}")

# --- the adaptation flights with a fault (issue 12's scenarios 3 and 5 over vcan + DDS) -------
# The aileron frozen at 26 s, after the first window, as a roll doublet moves it: the thread
# designs again on the model it holds, without the aileron; that cycle adopts a set or says why
# not, and the loop flies the last set adopted. (The damping the remaining surfaces reach on the
# truth is asserted by the lockstep scenario adaptation_frozen_aileron.)
if plant["adapt_frozen"] and fcs["adapt_frozen"]:
    # Not the excitation alone: whether it is still on at 26 s depends on how fast the first cycle
    # ran (CI: off, flagged 288 ms after the freeze; here: on, 84 ms).
    t_flag = check_frozen_aileron("adapt_frozen", 26.0, 0.1)
    cycles = cycles_of("adapt_frozen")
    redesigns = [c for c in cycles if c["trigger"] == "surface flagged"]
    # Every cycle on a window that ends after the flag (any trigger) designs without it.
    later = [c for c in cycles if t_flag is not None and c["window_end_s"] >= t_flag]
    check("adapt_frozen: the flagged aileron starts a design without it, which adopts a set or "
          "says why not; no later cycle designs with it",
          bool(redesigns) and all("aileron_cmd" not in c["surfaces"] for c in redesigns + later)
          and all(c["outcome"] == "adopt" or c["reason"] for c in redesigns), story_of(cycles))
    check_flies_last_adopted("adapt_frozen", cycles)

# The left wing-tip accelerometer reads NaN from 10 s, inside the first window: every window
# holding it is refused naming it, or leaves it out; no set is built on it.
if plant["bad_sensor"] and fcs["bad_sensor"]:
    cycles = cycles_of("bad_sensor")
    holding = [c for c in cycles if c["window_end_s"] > 10.0]
    check("bad_sensor: every window holding the NaN sensor is refused naming it, or leaves it out",
          bool(holding) and all(("wingtip_l_az" in c["reason"] and c["outcome"] != "adopt")
                                or "wingtip_l_az" in c["excluded_sensors"] for c in holding),
          story_of(cycles))
    check_flies_last_adopted("bad_sensor", cycles)


passed = sum(results)
failed = len(results) - passed
print(f"{passed} passed, {failed} failed")
sys.exit(0 if failed == 0 and passed > 0 else 1)
