#!/usr/bin/python3
"""An adaptation scenario (tests/adaptation/scenarios, issue 12) flown over a real bus: midaas-plant
and midaas-fcs as two processes on vcan0 (CAN actuators) and DDS on lo (sensors, pilot), lockstep,
the flight computer's own adaptation thread from SAS only with the scenario's library, events,
pilot and operator requests (the flight `adaptation_scenario.py` flies in one process). Inside the
User Mode Linux guest unless vcan works natively. Prints the cycles and the truth's verdict.

    hil_scenario.py SCENARIO.json [BUILD_DIR (build)] [SEED]

Exit 0 when both processes exit 0 and the truth stays stable (a towards-flutter scenario may
diverge: then 0 too, and it says so); 1 otherwise. The scenario's checks on the truth's damping
are the lockstep test's (ctest label adaptation); here the flight itself is the deliverable.
"""
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from adaptation_report import print_cycles  # noqa: E402
from adaptation_scenario import prepare  # noqa: E402


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    scenario_file = sys.argv[1]
    build = os.path.abspath(sys.argv[2] if len(sys.argv) > 2 else os.path.join(ROOT, "build"))
    seed = int(sys.argv[3]) if len(sys.argv) > 3 else None
    with open(scenario_file) as f:
        sc = json.load(f)
    bin_dir = os.path.join(build, "bin")
    name = os.path.splitext(os.path.basename(scenario_file))[0]
    work = os.path.join(build, "hil_scenario", name)
    shutil.rmtree(work, ignore_errors=True)
    flight = os.path.join(work, "scenario")
    requests = prepare(os.path.join(bin_dir, "midaas"), sc, flight, seed)
    # What hil_flights.sh's `scenario` flight reads: the plant's and the flight computer's flags
    # and the length.
    truth = sc["truth"]
    with open(os.path.join(flight, "plant_flags"), "w") as f:
        f.write(f"--config {truth['configuration']} --condition {truth['condition']} "
                f"--scenario {flight}/plant.json")
    with open(os.path.join(flight, "fcs_flags"), "w") as f:
        f.write(" ".join(requests))
    with open(os.path.join(flight, "seconds"), "w") as f:
        f.write(str(sc["seconds"]))
    flights = [os.path.join(ROOT, "tests", "hil", "hil_flights.sh"), bin_dir, work, "none",
               str(sc["seconds"]), "scenario"]
    # The guest runs the lockstep flight at about the simulated rate, half that beside a build.
    timeout = 3 * sc["seconds"] + 120
    if subprocess.run([os.path.join(HERE, "vcan-native"), "--up"]).returncode == 0:
        where, command = "natively", flights
    else:
        where = "in the UML guest"
        command = [os.path.join(ROOT, "tools", "uml-run"), "--mem", "768M", "--timeout",
                   str(timeout), "--"] + flights
    print(f"hil_scenario: {name} ({sc['seconds']} s) over vcan0 + DDS {where}", flush=True)
    try:
        run = subprocess.run(command, timeout=timeout + 60)
    except subprocess.TimeoutExpired:
        print(f"FAIL: the flights did not end within {timeout + 60} s")
        return 1
    if run.returncode != 0:
        print(f"FAIL: the flights exited {run.returncode}")
        return 1
    with open(os.path.join(work, "scenario.exit.json")) as f:
        status = json.load(f)
    with open(os.path.join(work, "scenario.plant.json")) as f:
        plant = json.load(f)
    with open(os.path.join(work, "scenario.jsonl")) as f:
        events = [json.loads(line) for line in f]
    print(f"== {name} over HIL: {sc['description']}")
    print_cycles([e for e in events if e["event"] in ("cycle", "rollback")])
    hz = plant.get("mode_hz", [])
    velocity = plant.get("mode_velocity_rms", [])
    if hz and velocity:
        print("truth modal velocity RMS: " + ", ".join(
            f"{f:.2f} Hz {v:.3g}" for f, v in zip(hz, velocity) if f < 20.0))
    print(f"truth: {'stable' if plant['stable'] else 'NOT stable: ' + plant['verdict']}; "
          f"midaas-fcs exit {status['fcs']}, midaas-plant exit {status['plant']}")
    may_diverge = sc["checks"]["kind"] == "towards_flutter"
    if status["fcs"] != 0 or status["plant"] != 0:
        print("FAIL: a process exited non-zero (logs in " + work + ")")
        return 1
    if not plant["stable"]:
        if may_diverge:
            print("diverged, as this scenario may (no damping gain inside the envelope for the "
                  "fluttering mode: README, issue 12)")
            return 0
        print("FAIL: the truth diverged")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
