#!/usr/bin/python3
"""Plots a stride-plant CSV log: torso height, pitch, vertical contact forces and penetration.

usage: /usr/bin/python3 plant/tools/plot_run.py LOG.csv OUT.png [--tmax S]
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    path, out = sys.argv[1], sys.argv[2]
    tmax = float(sys.argv[sys.argv.index("--tmax") + 1]) if "--tmax" in sys.argv else math.inf
    cols = {}
    with open(path) as f:
        reader = csv.DictReader(f)
        for row in reader:
            if float(row["time"]) > tmax:
                break
            for k in ("time", "torso_height", "pitch", "right_fz", "left_fz", "max_depth",
                      "dist_fx", "dist_ty"):
                cols.setdefault(k, []).append(float(row[k]))
    t = cols["time"]
    fig, ax = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    ax[0].plot(t, cols["torso_height"])
    ax[0].set_ylabel("torso height [m]")
    ax[1].plot(t, [math.degrees(p) for p in cols["pitch"]])
    ax[1].set_ylabel("pitch [deg]")
    ax[2].plot(t, cols["right_fz"], label="right foot")
    ax[2].plot(t, cols["left_fz"], label="left foot")
    ax[2].plot(t, [a + b for a, b in zip(cols["right_fz"], cols["left_fz"])], "k--", lw=0.8,
               label="sum")
    ax[2].set_ylabel("F_z [N]")
    ax[2].legend(loc="upper right")
    ax[3].plot(t, [1e3 * d for d in cols["max_depth"]])
    ax[3].set_ylabel("max penetration [mm]")
    ax[3].set_xlabel("sim time [s]")
    if any(cols["dist_fx"]):
        for a in ax:
            on = [ti for ti, fx in zip(t, cols["dist_fx"]) if fx != 0.0]
            a.axvspan(on[0], on[-1], color="orange", alpha=0.15)
    for a in ax:
        a.grid(True, alpha=0.3)
    fig.suptitle(path.split("/")[-1])
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    return 0


if __name__ == "__main__":
    sys.exit(main())
