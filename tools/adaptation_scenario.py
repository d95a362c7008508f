#!/usr/bin/python3
"""An adaptation scenario (issue 12): the flight computer's own adaptation thread flies a truth
the nominal library it carries does not contain (`midaas fly --adapt`, lockstep), then the
scenario's checks run on its run log, summary and telemetry. The same flight with the adaptation
off (SAS only) flies beside it. Prints the table: each set handed over, its targets' truth damping
before (SAS only) and after, the resonant response (accelerometers band-passed at the mode) before
the first set and at the end, and at the end with the adaptation off, time to adapt, verdicts.
Writes WORK_DIR/fig*.png like the paper's Figures 11-14 (tools/plot_adaptation.py).

    adaptation_scenario.py MIDAAS_BIN SCENARIO.json WORK_DIR [SEED]
(scenarios: tests/adaptation/scenarios; SEED replaces the flight's random seed: pilot targets,
turbulence, sensor noise)
"""
import json
import math
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from adaptation_report import print_cycles  # noqa: E402
from flight_metrics import band_accel_rms, quiet_spans, velocity_per_s  # noqa: E402

TRACKING = os.path.join(HERE, "..", "plant_sim", "node", "scenarios", "tracking_task.json")
FADE_S = 1.0  # fcs.json gains.fade_time_s
CYCLE_LATENCY_S = 1.0  # midaas fly --cycle-latency (default): a cycle's outcome after its window
LOOP_PERIOD_S = 0.004  # fcs.json loop.period_s
UNSTABLE = 4  # midaas fly's exit status when the flight was not stable


def adaptation_config(path):
    """The adaptation config the flight used, over the shipped defaults (fcs/config/adaptation.json,
    whose values are the compiled defaults: adaptation_config_test checks that)."""
    with open(os.path.join(HERE, "..", "fcs", "config", "adaptation.json")) as f:
        config = json.loads(re.sub(r"//[^\n]*", "", f.read()))
    with open(path) as f:
        flown = json.load(f)
    for key, value in flown.items():
        if isinstance(value, dict) and isinstance(config.get(key), dict):
            config[key].update(value)
        else:
            config[key] = value
    return config


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def prepare(midaas, sc, work, seed=None):
    """What a scenario's flight needs in WORK: the nominal library it carries (exported), its
    adaptation config and the plant's scenario (the tracking task with the scenario's events and
    pilot segments). Returns the operator requests as flight computer flags."""
    os.makedirs(work, exist_ok=True)
    library = []
    for configuration, condition in sc["library"]:
        name = f"{configuration}-{condition}.mat"
        subprocess.run([midaas, "model", "export", "--config", configuration, "--condition",
                        condition, "--out", os.path.join(work, name)], check=True,
                       stdout=subprocess.DEVNULL)
        library.append(name)
    with open(os.path.join(work, "adaptation.json"), "w") as f:
        json.dump({"nominal_models": library, **sc.get("adaptation", {})}, f)
    with open(TRACKING) as f:
        plant = json.load(f)
    plant["events"] = sc.get("events", [])
    plant["pilot"] = sc.get("pilot_segments", plant["pilot"])
    if seed is not None:
        plant["seed"] = seed
    with open(os.path.join(work, "plant.json"), "w") as f:
        json.dump(plant, f)
    return [a for t in sc.get("adaptation_requests_s", []) for a in ("--adapt-request-at", str(t))]


def main():
    midaas, scenario_file, work = sys.argv[1:4]
    with open(scenario_file) as f:
        sc = json.load(f)
    requests = prepare(midaas, sc, work, int(sys.argv[4]) if len(sys.argv) > 4 else None)
    log, summary, csv = (os.path.join(work, n) for n in ("run.jsonl", "summary.json", "run.csv"))
    flight = [midaas, "fly", "--config", sc["truth"]["configuration"], "--condition",
              sc["truth"]["condition"], "--gains", "none", "--seconds", str(sc["seconds"]),
              "--scenario", os.path.join(work, "plant.json")]
    off_summary, off_csv = os.path.join(work, "off_summary.json"), os.path.join(work, "off.csv")
    off = subprocess.run(flight + ["--summary", off_summary, "--out", off_csv],
                         capture_output=True, text=True)
    if off.returncode not in (0, UNSTABLE):
        print(off.stdout + off.stderr)
        fail(f"midaas fly (adaptation off) exited {off.returncode}")
    run = subprocess.run(flight + requests + ["--adapt", os.path.join(work, "adaptation.json"),
                                   "--adapt-log", log, "--summary", summary, "--out", csv],
                         capture_output=True, text=True)
    print(run.stdout)
    may_diverge = sc["checks"]["kind"] == "towards_flutter"
    if run.returncode != 0 and not (may_diverge and run.returncode == UNSTABLE):
        print(run.stderr)
        fail(f"midaas fly exited {run.returncode}")
    with open(summary) as f:
        s = json.load(f)
    with open(log) as f:
        events = [json.loads(line) for line in f]
    cycles = [e for e in events if e["event"] == "cycle"]
    a = s["adaptation"]
    print(f"== {os.path.basename(scenario_file)}: {sc['description']}")
    print_cycles(events)
    sets = [x for x in a["sets"] if not x["sas_only"]]
    end = float(sc["seconds"])
    if sets:
        first = sets[0]["time_s"]
        last = sets[-1]["time_s"] + FADE_S
        with open(off_summary) as f:
            off_modes = json.load(f)["all_modes"]
        quiet = quiet_spans(csv, after=last)
        print(f"first set handed over at {first:.2f} s, the last faded in at {last:.1f} s; the "
              "resonant response of its targets (modal-velocity RMS on the truth; accelerometers "
              "band-passed at the mode, RMS) from then on, against the same seconds with the "
              "adaptation off; 'quiet': only the seconds with the identification excitation "
              "paused (" + (", ".join(f"{a:.1f}-{b:.1f} s" for a, b in quiet) or "none") + "):")
        for t in sets[-1]["targets"] if last < end else []:
            before = band_accel_rms(csv, t["truth_hz"], span=(2.0, first))
            after = band_accel_rms(csv, t["truth_hz"], span=(last, end))
            off_after = band_accel_rms(off_csv, t["truth_hz"], span=(last, end))
            t["resonant_before"], t["resonant_after"] = before, after
            row = f"  {t['truth_hz']:6.2f} Hz {t['truth_label']:<34}"
            for name, spans in (("after", [(last, end)]), ("quiet", quiet)):
                if not spans:
                    continue
                on_v = span_rms(s["all_modes"], t["truth_hz"], spans)
                off_v = span_rms(off_modes, t["truth_hz"], spans)
                t[f"eta_dot_{name}"], t[f"eta_dot_{name}_off"] = on_v, off_v
                row += f" {name}: eta_dot {100 * (on_v / off_v - 1):+.0f} %"
            print(row + f"; accel {before:.4g} -> {after:.4g} m/s^2 "
                  f"({100 * (after / before - 1):+.0f} %), off {off_after:.4g} "
                  f"({100 * (after / off_after - 1):+.0f} %)")
    checks = sc["checks"]
    # Never a set outside the envelope on the truth it was flown on (the final truth: a set
    # handed over before a configuration change is judged in the scenario's own check).
    for x in sets:
        if x["time_s"] >= checks.get("envelope_from_s", 0.0) and not x["envelope_on_truth"]:
            fail(f"set {x['version']} lies outside the envelope on the truth:\n"
                 + x["envelope_failures"])
    subprocess.run(["/usr/bin/python3", os.path.join(HERE, "plot_adaptation.py"), "--off", off_csv,
                    "--on", csv, "--summary", summary, "--off-summary", off_summary, "--out", work,
                    "--title", os.path.basename(scenario_file)[:-5], "--hz"]
                   + [str(checks[k]) for k in ("flutter_hz",) if k in checks], check=True)
    with open(off_summary) as f:
        s["adaptation_off"] = json.load(f)
    s["work"] = work
    s["adaptation_config"] = adaptation_config(os.path.join(work, "adaptation.json"))
    with open(os.path.join(work, "resonant.json"), "w") as f:  # the robustness tool's figures
        json.dump(sets[-1]["targets"] if sets else [], f)
    globals()["check_" + checks["kind"]](checks, cycles, sets, s)
    adopted = [c for c in cycles if c["outcome"] == "adopt"]
    judged = "every set inside the envelope on the truth" if checks.get(
        "envelope_from_s", 0.0) <= end else "the envelope judged on the library in flight only"
    paused = [f"{t['truth_hz']:.2f} Hz {100 * (t['eta_dot_quiet'] / t['eta_dot_quiet_off'] - 1):+.0f} %"
              for t in (sets[-1]["targets"] if sets else []) if "eta_dot_quiet" in t]
    print(f"RESULT {os.path.basename(scenario_file)}: {len(adopted)} of {len(cycles)} cycles "
          f"adopted" + (f", first set at {sets[0]['time_s']:.1f} s" if sets else "") +
          f", {judged}" + ("; resonant response with the excitation paused, against SAS only: "
                           + ", ".join(paused) if paused else ""))
    print("PASS")


def span_rms(modes, hz, spans):
    """The truth's modal-velocity RMS of the mode nearest hz over the whole seconds of spans."""
    m = velocity_per_s(modes, hz)
    blocks = [b for t0, t1 in spans for b in m[int(math.ceil(t0)):int(t1)]]
    return math.sqrt(sum(b * b for b in blocks) / len(blocks)) if blocks else float("nan")


def reported_within(sets, tol, one_sided=False):
    """Each target's truth damping within tol of what its set reported (one_sided: at least the
    reported damping minus tol -- the report is never optimistic by more)."""
    for x in sets:
        for t in x["targets"]:
            short = t["zeta_reported"] - t["zeta_truth"]
            if short > tol or (not one_sided and -short > tol):
                fail(f"set {x['version']}: {t['hz']:.2f} Hz reported zeta {t['zeta_reported']:.4f},"
                     f" truth {t['zeta_truth']:.4f}")


def damps_on_truth(x, truth="the truth"):
    """Set x designs at least one target, and each gains damping on the truth beyond SAS alone."""
    if not x["targets"]:
        fail(f"set {x['version']} designs no target")
    for t in x["targets"]:
        if not t["zeta_truth"] > t["zeta_truth_sas"]:
            fail(f"set {x['version']}: {t['truth_hz']:.2f} Hz zeta {t['zeta_truth']:.4f} on "
                 f"{truth}, SAS alone {t['zeta_truth_sas']:.4f}")


def check_adopts(checks, cycles, sets, s):
    if not sets:
        fail("no set was adopted")
    if sets[0]["time_s"] > checks["adopt_by_s"]:
        fail(f"first set at {sets[0]['time_s']:.2f} s, later than {checks['adopt_by_s']} s")
    reported_within(sets, checks["zeta_tolerance"])
    for x in sets:
        damps_on_truth(x)
    if not s["stable"]:
        fail("the closed loop is not stable")


def check_stores_release(checks, cycles, sets, s):
    release = checks["release_s"]
    before = [x for x in sets if x["time_s"] < release]
    after = [x for x in sets if x["time_s"] >= release]
    if not before or not after:
        fail(f"need a set before and after the release at {release} s "
             f"({len(before)} before, {len(after)} after)")
    # Within N windows of the release: each window, the cycle's latency, and the loop step by
    # which the excitation asked for at the release reaches the data.
    due = (release + checks["adapt_within_windows"] * s["adaptation_config"]["window_s"]
           + CYCLE_LATENCY_S + LOOP_PERIOD_S)
    if after[0]["time_s"] > due + 1e-9:
        fail(f"first set after the release at {after[0]['time_s']:.3f} s, later than {due:.3f} s "
             f"({checks['adapt_within_windows']} windows)")
    # Restored: the first set designed after the release damps each of its targets on the new
    # truth beyond SAS alone, and no report after the release is optimistic by more than 0.01.
    damps_on_truth(after[0], "the new truth")
    reported_within(after, checks["zeta_tolerance"], one_sided=True)
    old = before[-1]
    print(f"set {old['version']} (before the release) on the new truth: " + ", ".join(
        f"{t['truth_hz']:.2f} Hz zeta {t['zeta_truth']:.4f} (reported {t['zeta_reported']:.4f}, "
        f"SAS alone {t['zeta_truth_sas']:.4f})" for t in old["targets"]))
    if not s["stable"]:
        fail("the closed loop is not stable")


def check_frozen_surface(checks, cycles, sets, s):
    """The frozen surface is flagged after the freeze, within detect_within_s; no cycle whose window
    ends after the flag designs with it; a set flown before the freeze is redesigned without it
    ("surface flagged"), and a freeze before any set leaves it out of the first one."""
    frozen, t0 = checks["surface"], checks["freeze_s"]
    flagged = s["surface_flag_time_s"][frozen]
    if not t0 <= flagged <= t0 + checks["detect_within_s"]:
        fail(f"{frozen} flagged at {flagged:.3f} s, not within {checks['detect_within_s']} s after "
             f"the freeze at {t0} s (-1: never)")
    print(f"{frozen} frozen at {t0} s, flagged at {flagged:.3f} s")
    for c in cycles:
        if c["window_end_s"] >= flagged and frozen in c["surfaces"]:
            fail(f"cycle {c['cycle']} ({c['trigger']}, window to {c['window_end_s']:.2f} s) "
                 f"designed with the frozen {frozen}")
    redesigns = [c for c in cycles if c["trigger"] == "surface flagged"]
    if any(x["time_s"] < t0 for x in sets) and not redesigns:
        fail("no redesign after the surface was flagged")
    after = [x for x in sets if x["time_s"] >= flagged]
    if not after:
        fail(f"no set handed over after {frozen} was flagged")
    print("after the freeze the remaining surfaces reach: " + ", ".join(
        f"{t['truth_hz']:.2f} Hz zeta {t['zeta_truth']:.4f} (SAS alone {t['zeta_truth_sas']:.4f})"
        for t in after[-1]["targets"]))
    damps_on_truth(after[-1])
    reported_within(after, checks["zeta_tolerance"], one_sided=True)
    if redesigns:
        print(f"redesigns without {frozen}: " + ", ".join(
            f"cycle {c['cycle']} {c['outcome']}" for c in redesigns))
    if not s["stable"]:
        fail("the closed loop is not stable")


def check_bad_data(checks, cycles, sets, s):
    sensor, t0 = checks["sensor"], checks["fault_s"]
    seen = False
    for c in cycles:
        window = (c["window_end_s"] - 20.0, c["window_end_s"])
        if c["trigger"] == "surface flagged" or window[1] < t0:
            continue
        seen = True
        if c["outcome"] == "adopt":
            fail(f"cycle {c['cycle']} (window to {c['window_end_s']:.1f} s, with {sensor} bad) "
                 "published a set")
        if sensor not in c["reason"]:
            fail(f"cycle {c['cycle']} refused without naming {sensor}: {c['reason']}")
    if not seen:
        fail("no cycle saw the bad sensor")
    for x in sets:
        if x["time_s"] > t0:
            fail(f"set {x['version']} was handed over at {x['time_s']:.2f} s, after {sensor} "
                 "went bad")


def check_guard(checks, cycles, sets, s):
    """After the first swap the response grows while the guard watches it: the loop is rolled
    back to what it flew before (SAS only), under a new version, reported; the flight stays stable
    and adaptation designs again afterwards."""
    with open(os.path.join(s["work"], "run.jsonl")) as f:
        rollbacks = [e for e in map(json.loads, f) if e["event"] == "rollback"]
    if not sets:
        fail("no set was adopted")
    first = sets[0]
    guard = s["adaptation_config"]["guard"]
    # settle_s covers the fade; the last watched block may complete just after the watch.
    due = first["time_s"] + guard["settle_s"] + guard["watch_s"] + guard["block_s"]
    mine = [r for r in rollbacks if r["from_version"] == first["version"]]
    if not mine:
        fail(f"set {first['version']} was not rolled back (rollbacks: {rollbacks})")
    r = mine[0]
    print(f"guard: set {r['from_version']} rolled back at {r['time_s']:.2f} s (flexible response "
          f"{r['level_before']:.3g} -> {r['level_now']:.3g}) to "
          f"{'SAS only' if r['to_version'] == 0 else 'set %d' % r['to_version']}, published as "
          f"set {r['published_version']}")
    if not first["time_s"] < r["time_s"] <= due:
        fail(f"the rollback at {r['time_s']:.2f} s is outside the guard's watch "
             f"({first['time_s']:.2f} - {due:.2f} s)")
    if r["to_version"] != 0 or r["published_version"] <= r["from_version"]:
        fail("the loop was not rolled back to SAS only under a new version")
    later = [x for x in sets if x["time_s"] > r["time_s"]]
    if not later:
        fail("no set adopted after the rollback")
    print(f"adaptation resumed: set {later[0]['version']} at {later[0]['time_s']:.2f} s")
    if not s["stable"]:
        fail("the closed loop is not stable")


def check_towards_flutter(checks, cycles, sets, s):
    """The same flight with the adaptation off diverges; with it on, every cycle that sees the
    flutter mode lightly damped names it as a target, damped or left out with its binding bound.
    Whether the aircraft stays stable with adaptation on is printed, not assumed."""
    off = s["adaptation_off"]
    if off["stable"]:
        fail("with the adaptation off the flight did not diverge: the scenario does not reach "
             "flutter")
    print(f"adaptation off: diverges -- {off['verdict']}")
    hz, light = checks["flutter_hz"], checks["light_zeta"]
    near = lambda f: abs(f - hz) <= 0.03 * hz  # noqa: E731
    seen_light = targeted = False
    for c in cycles:
        modes = [m for m in c["identified_modes"] if near(m["hz"])]
        if not modes:
            print(f"  cycle {c['cycle']} (window to {c['window_end_s']:.0f} s): flutter mode not "
                  "identified")
            continue
        m = min(modes, key=lambda m: abs(m["hz"] - hz))
        target = [t for t in c["targets"] if near(t["hz"])]
        print(f"  cycle {c['cycle']} (window to {c['window_end_s']:.0f} s): identified "
              f"{m['hz']:.3f} Hz zeta {m['zeta']:.4f}" + (
                  f"; {target[0]['status']}, zeta {target[0]['zeta_reported']:.4f} ("
                  f"{target[0]['binding']})" if target else "; not a target"))
        if m["zeta"] < light:
            seen_light = True
            targeted |= bool(target)
            if not target and c["outcome"] != "failed":
                fail(f"cycle {c['cycle']} identified the flutter mode at zeta {m['zeta']:.4f} and "
                     "did not make it a target")
    if not seen_light:
        fail(f"no cycle identified the flutter mode near {hz} Hz below zeta {light}")
    # A failed cycle names no targets; at least one that saw the mode light must have judged it.
    if not targeted:
        fail(f"every cycle that identified the flutter mode near {hz} Hz light failed")
    verdict = "stable" if s["stable"] else "diverges -- " + s["verdict"]
    print(f"adaptation on: {verdict}")


if __name__ == "__main__":
    main()
