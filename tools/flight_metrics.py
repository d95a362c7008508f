"""Flight metrics shared by the demo's comparison (fly_compare.py), the flight tests
(tests/fcs/fly_checks.py) and the adaptation scenarios: the resonant response of a structural
mode as the sensors see it."""
import csv

import numpy as np
from scipy import signal

ACCEL_QUANTITIES = (6, 7, 8)  # ax ay az of each location (9 quantities per location)


def band_accel(csv_file, hz, rate_hz=250.0, width=0.15):
    """(t, filtered): the accelerometer channels of `midaas fly --out` telemetry, band-passed to
    +/- width around hz (4th-order Butterworth, zero phase), one column per channel."""
    with open(csv_file) as f:
        rows = csv.reader(f)
        header = next(rows)
        cols = [i for i, name in enumerate(header)
                if name.startswith("y") and name[1:].isdigit()
                and int(name[1:]) % 9 in ACCEL_QUANTITIES]
        t_col = header.index("t_s")
        table = [r for r in rows]
        data = np.array([[float(r[i]) for i in cols] for r in table])
        t = np.array([float(r[t_col]) for r in table])
    sos = signal.butter(2, [(1 - width) * hz, (1 + width) * hz], btype="bandpass", fs=rate_hz,
                        output="sos")
    return t, signal.sosfiltfilt(sos, data - data.mean(axis=0), axis=0)


def band_accel_rms(csv_file, hz, rate_hz=250.0, width=0.15, span=None):
    """RMS over the accelerometer channels band-passed at hz (band_accel); span=(t0, t1): only
    those seconds of the filtered record."""
    t, filtered = band_accel(csv_file, hz, rate_hz, width)
    if span is not None:
        filtered = filtered[(t >= span[0]) & (t < span[1])]
    return float(np.sqrt(np.mean(filtered ** 2)))


def velocity_per_s(modes, hz):
    """The truth's modal-velocity RMS per second of the mode nearest hz (`midaas fly --summary`:
    all_modes[].eta_dot_rms_per_s)."""
    return min(modes, key=lambda m: abs(m["hz"] - hz))["eta_dot_rms_per_s"]


def quiet_spans(csv_file, after=0.0, min_s=2.0):
    """[(t0, t1)] from `after` on where the adaptation's identification excitation was off on
    every surface (telemetry exc_* columns), each at least min_s long: the resonant response
    the aircraft flies with between identification windows."""
    with open(csv_file) as f:
        rows = csv.reader(f)
        header = next(rows)
        cols = [i for i, name in enumerate(header) if name.startswith("exc_")]
        t_col = header.index("t_s")
        marks = [(float(r[t_col]), all(float(r[i]) == 0.0 for i in cols)) for r in rows]
    spans, start = [], None
    for t, quiet in marks + [(float("inf"), False)]:
        if quiet and t >= after and start is None:
            start = t
        elif not quiet and start is not None:
            end = min(t, marks[-1][0])
            if end - start >= min_s:
                spans.append((start, end))
            start = None
    return spans
