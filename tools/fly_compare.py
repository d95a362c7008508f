#!/usr/bin/python3
"""The demo's comparison table from `midaas fly --summary` files (and their `--out` telemetry):
   fly_compare.py SAS.json [MIDAAS.json [SAS.csv MIDAAS.csv]]
Per problem mode: truth damping (open loop, with G on the truth model), the resonant response
(RMS modal velocity) and the accelerometers band-passed to +/- 15 % around it; rigid-body tracking
error; steps at a surface limit; stability verdict; loop compute time. Ends with one line saying
which of issue 11's flight targets were met."""
import json
import sys

from flight_metrics import band_accel_rms

runs = [json.load(open(p)) for p in sys.argv[1:3]]
csvs = sys.argv[3:5] if len(sys.argv) >= 5 else []
names = ["SAS only", "SAS + MIDAAS"][: len(runs)]


def row(label, values, fmt="{:14.5g}", change=True):
    cells = "".join(fmt.format(v) for v in values)
    extra = ""
    if change and len(values) == 2 and isinstance(values[0], float) and values[0] != 0:
        extra = f"{100 * (values[1] - values[0]) / values[0]:+9.1f} %"
    print(f"{label:38s}{cells}{extra}")


print("== flights compared (truth figures from the plant node)")
print(f"{'':38s}" + "".join(f"{n:>14s}" for n in names) + ("    change" if len(runs) == 2 else ""))
for i, m in enumerate(runs[0]["modes"]):
    print(f"{m['label'][:26]} {m['hz']:.2f} Hz")
    row("  truth damping zeta", [r["modes"][i]["zeta_closed"] for r in runs], "{:14.4f}", False)
    row("  resonant response: modal velocity RMS", [r["modes"][i]["eta_dot_rms"] for r in runs])
    if csvs:
        row("  accel band-passed +/-15 % (m/s^2)", [band_accel_rms(c, m["hz"]) for c in csvs])
row("flexible accel RMS, all modes (m/s^2)", [r["flex_accel_rms"] for r in runs])
row("rigid tracking error RMS (rad)", [r["tracking_rms"] for r in runs])
for k, name in enumerate(("stabilator", "aileron", "rudder")):
    row(f"steps at a {name} limit", [float(r["saturated_steps"][k]) for r in runs], "{:14.0f}",
        False)
row("closed-loop spectral radius", [r["spectral_radius"] for r in runs], "{:14.6f}", False)
print(f"{'closed loop stable':38s}" + "".join(f"{('yes' if r['stable'] else 'NO'):>14s}"
                                             for r in runs))
row("loop compute p50 (us)", [r["compute_p50_us"] for r in runs], "{:14.2f}", False)
row("loop compute p99 (us)", [r["compute_p99_us"] for r in runs], "{:14.2f}", False)
if len(runs) == 2:
    sas, mid = runs
    met, missed = [], []
    for s, m in zip(sas["modes"], mid["modes"]):
        fall = 1 - m["eta_dot_rms"] / s["eta_dot_rms"]
        what = f"{m['hz']:.2f} Hz zeta {m['zeta_closed']:.3f} resonant response -{100 * fall:.0f} %"
        if m["zeta_closed"] >= 0.10:
            (met if fall >= 0.40 else missed).append(what)
        else:
            missed.append(what + " (below zeta 0.10)")
    tracking = (mid["tracking_rms"] - sas["tracking_rms"]) / sas["tracking_rms"]
    (met if abs(tracking) <= 0.05 else missed).append(f"tracking {100 * tracking:+.2f} %")
    sat = all(a <= b for a, b in zip(mid["saturated_steps"], sas["saturated_steps"]))
    (met if sat else missed).append("surface limits " + ("no more often" if sat else "more often")
                                    + " than SAS only")
    (met if mid["stable"] else missed).append("stable" if mid["stable"] else "UNSTABLE")
    print("MIDAAS: met: " + "; ".join(met) + (" | not met: " + "; ".join(missed) if missed else
                                               " | every target met"))
