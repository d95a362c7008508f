"""Checks on `midaas fly --summary` files that the flight tests share. Each check prints
PASS/FAIL with its figure; `passed()` says whether all did."""
import json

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


def flies_like_sas_and_damps(sas, mid):
    """SAS + MIDAAS against SAS only over the same flight: stable, rigid tracking within 5 %,
    the first problem mode's flexible acceleration at least 20 % lower."""
    check("SAS + MIDAAS stable in turbulence", mid["stable"], mid["verdict"] or "stable")
    change = (mid["tracking_rms"] - sas["tracking_rms"]) / sas["tracking_rms"]
    check("rigid tracking within 5 % of SAS only", abs(change) <= 0.05, f"{100 * change:+.2f} %")
    a0, a1 = sas["modes"][0]["accel_rms"], mid["modes"][0]["accel_rms"]
    check(f"{sas['modes'][0]['hz']:.2f} Hz response lower", a1 < 0.8 * a0,
          f"{a0:.4g} -> {a1:.4g} m/s^2")


def passed():
    return _ok
