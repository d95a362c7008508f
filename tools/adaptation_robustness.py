#!/usr/bin/python3
"""Issue 12's robustness figure: an adaptation scenario over many fresh seeds. Counts the cycles
adopted and refused (by stage of the reason), and checks that no adopted set ever violates the
envelope on the truth or misreports its damping by more than the scenario allows, and sums up
the resonant response the last sets fly with while the excitation is paused.

    adaptation_robustness.py MIDAAS_BIN SCENARIO.json WORK_DIR [SEEDS (40)]
"""
import collections
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    midaas, scenario, work = sys.argv[1:4]
    seeds = int(sys.argv[4]) if len(sys.argv) > 4 else 40
    cycles = adopted = violations = failed_runs = 0
    quiet = []  # per target of each flight's last set: modal velocity paused / adaptation off
    reasons = collections.Counter()
    for seed in range(1000, 1000 + seeds):
        out = os.path.join(work, f"seed{seed}")
        run = subprocess.run(["/usr/bin/python3", os.path.join(HERE, "adaptation_scenario.py"),
                              midaas, scenario, out, str(seed)], capture_output=True, text=True)
        if run.returncode != 0:
            failed_runs += 1
            lines = (run.stdout + run.stderr).strip().splitlines()
            print(f"seed {seed}: " + next((x for x in lines if x.startswith("FAIL")),
                                          lines[-1] if lines else "FAIL (no output)"))
        with open(os.path.join(out, "run.jsonl")) as f:
            for line in f:
                c = json.loads(line)
                if c["event"] != "cycle":
                    continue
                cycles += 1
                if c["outcome"] == "adopt":
                    adopted += 1
                else:
                    reasons[c["reason"].split(":")[0]] += 1
        with open(os.path.join(out, "summary.json")) as f:
            for x in json.load(f)["adaptation"]["sets"]:
                if not x["sas_only"] and not x["envelope_on_truth"]:
                    violations += 1
        resonant = os.path.join(out, "resonant.json")
        if os.path.exists(resonant):
            with open(resonant) as f:
                quiet += [t["eta_dot_quiet"] / t["eta_dot_quiet_off"] - 1
                          for t in json.load(f) if "eta_dot_quiet" in t]
    print(f"{os.path.basename(scenario)} over {seeds} seeds: {adopted} of {cycles} cycles adopted "
          f"({100.0 * adopted / max(cycles, 1):.0f} %), refusals by stage: {dict(reasons)}; "
          f"adopted sets outside the envelope on the truth: {violations}; runs failing their "
          f"checks: {failed_runs}")
    if quiet:
        quiet.sort()
        print(f"resonant response of the last set's targets while the excitation is paused, "
              f"modal-velocity RMS against the same seconds with the adaptation off, over "
              f"{len(quiet)} targets: median {100 * quiet[len(quiet) // 2]:+.0f} %, range "
              f"{100 * quiet[0]:+.0f} to {100 * quiet[-1]:+.0f} %")


if __name__ == "__main__":
    main()
