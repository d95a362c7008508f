"""Flight metrics shared by the demo's comparison (fly_compare.py) and the flight tests
(tests/fcs/fly_checks.py): the resonant response of a structural mode as the sensors see it."""
import csv

import numpy as np
from scipy import signal

ACCEL_QUANTITIES = (6, 7, 8)  # ax ay az of each location (9 quantities per location)


def band_accel_rms(csv_file, hz, rate_hz=250.0, width=0.15):
    """RMS over the accelerometer channels of `midaas fly --out` telemetry, band-passed to
    +/- width around hz (4th-order Butterworth, zero phase)."""
    with open(csv_file) as f:
        rows = csv.reader(f)
        header = next(rows)
        cols = [i for i, name in enumerate(header)
                if name.startswith("y") and name[1:].isdigit()
                and int(name[1:]) % 9 in ACCEL_QUANTITIES]
        data = np.array([[float(r[i]) for i in cols] for r in rows])
    sos = signal.butter(2, [(1 - width) * hz, (1 + width) * hz], btype="bandpass", fs=rate_hz,
                        output="sos")
    filtered = signal.sosfiltfilt(sos, data - data.mean(axis=0), axis=0)
    return float(np.sqrt(np.mean(filtered ** 2)))
