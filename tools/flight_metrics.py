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


def band_accel_blocks(csv_file, hz, block_s=1.0, rate_hz=250.0, width=0.15):
    """(block start times, RMS per block) of the band-passed accelerometers: the resonant
    response over a flight."""
    t, filtered = band_accel(csv_file, hz, rate_hz, width)
    n = max(1, int(round(block_s * rate_hz)))
    blocks = len(t) // n
    rms = [float(np.sqrt(np.mean(filtered[k * n:(k + 1) * n] ** 2))) for k in range(blocks)]
    return [float(t[k * n]) for k in range(blocks)], rms
