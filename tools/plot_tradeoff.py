#!/usr/bin/python3
"""The trade-off fronts of `midaas synth --tradeoff DIR`: per target, the damping reached along
its design family against the worst spill-over margin, the surface activity (share of authority
at the configured sigma multiple) and ||K||, with the envelope's bounds and the safe points
marked. Usage: plot_tradeoff.py FRONTS.json DIR (writes tradeoff.png)."""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

data = json.load(open(sys.argv[1]))
out_dir = sys.argv[2]
fronts = data["fronts"]
fig, axes = plt.subplots(1, 3, figsize=(15, 4.8))
for f in fronts:
    pts = f["points"]
    z = [p["zeta"] for p in pts]
    label = f"{f['frequency_hz']:.2f} Hz (open {f['damping_open']:.3f})"
    for ax, key in zip(axes, ("spill_margin", "activity_share", "gain_norm")):
        line, = ax.plot([p[key] for p in pts], z, "-", lw=1, label=label)
        safe = [(p[key], p["zeta"]) for p in pts if p["safe"]]
        if safe:
            ax.plot(*zip(*safe), "o", color=line.get_color(), ms=4)
        unsafe = [(p[key], p["zeta"]) for p in pts if not p["safe"]]
        if unsafe:
            ax.plot(*zip(*unsafe), "x", color=line.get_color(), ms=4)
for ax in axes:
    ax.axhline(data["target_damping"], color="0.5", ls="--", lw=0.8)
    ax.set_ylabel("target damping ζ reached")
    ax.grid(True, alpha=0.3)
axes[0].axvline(0.0, color="r", lw=0.8)
axes[0].set_xlabel("worst spill-over margin (ζ − required; ≥ 0 inside)")
axes[1].axvline(data["activity_authority_share"], color="r", lw=0.8)
axes[1].set_xlabel(f"surface activity ({data['activity_sigmas']:g}σ, share of authority)")
axes[1].set_xscale("log")
axes[2].set_xscale("log")
axes[2].set_xlabel("‖K‖")
axes[0].legend(fontsize=8)
fig.suptitle("MIDAAS trade-off fronts: o inside the envelope, x outside; red: the bound")
fig.tight_layout()
fig.savefig(os.path.join(out_dir, "tradeoff.png"), dpi=110)
print(f"front plot written to {os.path.join(out_dir, 'tradeoff.png')}")
