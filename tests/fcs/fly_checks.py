"""Checks on `midaas fly --summary` files that the flight tests share. Each check prints
PASS/FAIL with its figure; `passed()` says whether all did."""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from flight_metrics import band_accel_rms  # noqa: E402

_ok = True


def load(*files):
    def one(name):
        with open(name) as f:
            return json.load(f)
    return [one(f) for f in files]


def check(what, cond, detail):
    global _ok
    print(f"{'PASS' if cond else 'FAIL'}: {what} ({detail})")
    _ok = _ok and cond


def flies_like_sas_and_damps(sas, mid, sas_csv=None, mid_csv=None, min_damped=1):
    """SAS + MIDAAS against SAS only over the same flight (issue 11's flight metric): stable;
    each mode the set takes to zeta >= 0.10 on the truth has its resonant response, the modal
    velocity RMS, at least 40 % lower (the accelerometers band-passed to +/- 15 % around it are
    printed beside it when the telemetry is given); at least `min_damped` such modes; rigid
    tracking within 5 %; no surface at its limits more often than with SAS only."""
    check("SAS + MIDAAS stable in turbulence", mid["stable"], mid["verdict"] or "stable")
    damped = 0
    for s, m in zip(sas["modes"], mid["modes"]):
        v0, v1 = s["eta_dot_rms"], m["eta_dot_rms"]
        band = ""
        if sas_csv and mid_csv:
            b0, b1 = band_accel_rms(sas_csv, m["hz"]), band_accel_rms(mid_csv, m["hz"])
            band = f"; accel band-passed +/-15 %: {b0:.4g} -> {b1:.4g} m/s^2"
        detail = f"zeta {m['zeta_closed']:.4f}, modal velocity RMS {v0:.4g} -> {v1:.4g}{band}"
        if m["zeta_closed"] >= 0.10:
            damped += 1
            check(f"{m['hz']:.2f} Hz resonant response >= 40 % lower", v1 <= 0.6 * v0, detail)
        else:
            print(f"INFO: {m['hz']:.2f} Hz below zeta 0.10, not judged ({detail})")
    check(f"modes taken to zeta >= 0.10: at least {min_damped}", damped >= min_damped, damped)
    change = (mid["tracking_rms"] - sas["tracking_rms"]) / sas["tracking_rms"]
    check("rigid tracking within 5 % of SAS only", abs(change) <= 0.05, f"{100 * change:+.2f} %")
    for i, name in enumerate(("stabilator", "aileron", "rudder")):
        n0, n1 = sas["saturated_steps"][i], mid["saturated_steps"][i]
        check(f"{name} at its limits no more often than SAS only", n1 <= n0,
              f"{n0} -> {n1} steps")


def passed():
    return _ok
