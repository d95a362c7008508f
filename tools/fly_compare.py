#!/usr/bin/python3
"""The demo's comparison table from `midaas fly --summary` files:
   fly_compare.py SAS.json [MIDAAS.json]
Per problem mode: truth damping (open loop, with G on the truth model) and RMS modal velocity;
flexible acceleration RMS; rigid-body tracking error; stability verdict; loop compute time."""
import json
import sys

runs = [json.load(open(p)) for p in sys.argv[1:3]]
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
    label = f"{m['label'][:26]} {m['hz']:.2f} Hz"
    print(label)
    row("  truth damping zeta", [r["modes"][i]["zeta_closed"] for r in runs], "{:14.4f}", False)
    row("  modal velocity RMS", [r["modes"][i]["eta_dot_rms"] for r in runs])
    row("  its flexible accel RMS (m/s^2)", [r["modes"][i]["accel_rms"] for r in runs])
row("flexible accel RMS (m/s^2)", [r["flex_accel_rms"] for r in runs])
# The accelerometers' flexible content by mode (SAS only): the problem modes need not dominate it.
shares = sorted(runs[0]["all_modes"], key=lambda m: -m["accel_rms"])[:3]
print("  largest shares (SAS only): " + ", ".join(
    f"{m['label']} {m['hz']:.2f} Hz {m['accel_rms']:.3g}" for m in shares))
row("rigid tracking error RMS (rad)", [r["tracking_rms"] for r in runs])
row("closed-loop spectral radius", [r["spectral_radius"] for r in runs], "{:14.6f}", False)
print(f"{'closed loop stable':38s}" + "".join(f"{('yes' if r['stable'] else 'NO'):>14s}"
                                             for r in runs))
row("loop compute p50 (us)", [r["compute_p50_us"] for r in runs], "{:14.2f}", False)
row("loop compute p99 (us)", [r["compute_p99_us"] for r in runs], "{:14.2f}", False)
if len(runs) == 2:
    fs, fm = runs[0]["flex_accel_rms"], runs[1]["flex_accel_rms"]
    ts, tm = runs[0]["tracking_rms"], runs[1]["tracking_rms"]
    print(f"MIDAAS: flexible response {100 * (1 - fm / fs):.1f} % lower (target >= 50 %), "
          f"tracking error {100 * (tm - ts) / ts:+.2f} % (target within 5 %)")
