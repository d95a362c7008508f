#!/usr/bin/python3
"""Time histories of an adaptation scenario like the paper's Figures 11-14, the same flight with
the adaptation thread off (SAS only) and on, from the loop's telemetry (`midaas fly --out`):
   plot_adaptation.py --off OFF.csv --on ON.csv --summary SUMMARY.json --off-summary OFF.json
                      --out DIR [--title T] [--hz F ...]
Writes DIR/fig11_stick.png (pilot stick), fig12_airspeed.png (the paper's Mach number: the speed
perturbation at the cg), fig13_roll_angle.png (the roll rate at the cg integrated), fig14_yaw_rate.png
(yaw rate at the cg), and fig_resonant.png (each adopted target's resonant response: the truth's
modal-velocity RMS per second, from the summaries, with every hand-over marked and the seconds of
identification excitation shaded)."""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from flight_metrics import quiet_spans, velocity_per_s  # noqa: E402
from plot_flight import channel, load  # noqa: E402

RUNS = (("adaptation off (SAS only)", "tab:gray"), ("adaptation on", "tab:blue"))


def one_figure(path, title, ylabel, series):
    """series: [(label, color, t, values)] on one axis."""
    fig, ax = plt.subplots(figsize=(10, 3.6))
    for label, color, t, v in series:
        ax.plot(t, v, color=color, lw=0.7, label=label)
    ax.set_xlabel("time (s)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--off", required=True)
    ap.add_argument("--on", required=True)
    ap.add_argument("--summary", required=True)
    ap.add_argument("--off-summary", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default="")
    ap.add_argument("--hz", type=float, nargs="*", default=[], help="more modes to watch")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    runs = [(label, color, load(path)) for (label, color), path in zip(RUNS, (a.off, a.on))]
    with open(a.summary) as f:
        on_summary = json.load(f)
    handovers = on_summary["adaptation"]["sets"]
    with open(a.off_summary) as f:
        modes = {"off": json.load(f)["all_modes"], "on": on_summary["all_modes"]}
    sets = [x for x in handovers if not x["sas_only"]]
    prefix = a.title + ": " if a.title else ""

    fig, ax = plt.subplots(3, 1, figsize=(10, 6), sharex=True)
    for i, axis in enumerate(("stick_pitch", "stick_roll", "stick_yaw")):
        for label, color, d in runs:
            ax[i].plot(d["t"], d[axis], color=color, lw=0.7, label=label)
        ax[i].set_ylabel(axis.replace("_", " "))
        ax[i].grid(alpha=0.3)
    ax[0].legend(fontsize=7)
    ax[2].set_xlabel("time (s)")
    fig.suptitle(prefix + "pilot inputs (Figure 11)")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "fig11_stick.png"), dpi=110)
    plt.close(fig)

    one_figure(os.path.join(a.out, "fig12_airspeed.png"), prefix + "speed (Figure 12)",
               "cg u perturbation (m/s)",
               [(label, color, d["t"], d[channel("cg_u")]) for label, color, d in runs])
    dt = [np.diff(d["t"], prepend=d["t"][0]) for _, _, d in runs]
    one_figure(os.path.join(a.out, "fig13_roll_angle.png"), prefix + "roll angle (Figure 13)",
               "integrated cg p (rad)",
               [(label, color, d["t"], np.cumsum(np.array(d[channel("cg_p")]) * h))
                for (label, color, d), h in zip(runs, dt)])
    one_figure(os.path.join(a.out, "fig14_yaw_rate.png"), prefix + "yaw rate (Figure 14)",
               "cg r (rad/s)",
               [(label, color, d["t"], d[channel("cg_r")]) for label, color, d in runs])

    targets = sorted({round(t["truth_hz"], 2) for x in sets for t in x["targets"]} |
                     {round(f, 2) for f in a.hz})
    fig, axes = plt.subplots(max(1, len(targets)), 1, figsize=(10, 2.6 * max(1, len(targets))),
                             sharex=True, squeeze=False)
    end = on_summary["seconds"]
    quiet = quiet_spans(a.on, min_s=0.0)
    excited = [(b0, b1) for b0, b1 in zip([0.0] + [q[1] for q in quiet], [q[0] for q in quiet] + [end])
               if b1 > b0]
    for ax, hz in zip(axes[:, 0], targets or [None]):
        if hz is not None:
            for (label, color), run in zip(RUNS, ("off", "on")):
                rms = velocity_per_s(modes[run], hz)
                ax.semilogy(np.arange(len(rms)) + 0.5, rms, color=color, lw=0.9, label=label)
            ax.set_ylabel(f"{hz:.2f} Hz eta_dot")
        for b0, b1 in excited:
            ax.axvspan(b0, b1, color="tab:orange", alpha=0.12, lw=0)
        for x in handovers:  # a set green, SAS only (a rollback) red
            ax.axvline(x["time_s"], color="tab:red" if x["sas_only"] else "tab:green", lw=0.6,
                       ls="--")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    axes[-1, 0].set_xlabel("time (s); dashed: a set handed over (red: back to SAS only); "
                           "shaded: identification excitation on")
    fig.suptitle(prefix + "resonant response (truth modal-velocity RMS per second at each target)")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "fig_resonant.png"), dpi=110)
    plt.close(fig)
    print(f"plots written to {a.out}/fig11_stick.png ... fig14_yaw_rate.png, fig_resonant.png")


if __name__ == "__main__":
    main()
