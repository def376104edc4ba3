#!/usr/bin/python3
"""Plots a plant run log (CSV) driven by stride-wbc: torso height, roll/pitch, CoM drift and the
vertical contact forces. The CoM comes from <csv>.com.csv when present (written by the closed-loop
tests), else the base position stands in for it.

    /usr/bin/python3 services/wbc/tools/plot_run.py RUN.csv OUT.png [title]
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0].keys()} if rows else {}


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    log = read(sys.argv[1])
    title = sys.argv[3] if len(sys.argv) > 3 else os.path.basename(sys.argv[1])
    t = log["time"]
    com_path = sys.argv[1] + ".com.csv"
    if os.path.exists(com_path):
        com = read(com_path)
        cx, cy, label = com["com_x"], com["com_y"], "CoM"
    else:
        cx, cy, label = log["base_x"], log["base_y"], "base"
    drift = [((x - cx[0]) ** 2 + (y - cy[0]) ** 2) ** 0.5 for x, y in zip(cx, cy)]

    fig, ax = plt.subplots(4, 1, figsize=(9, 11), sharex=True)
    ax[0].plot(t, log["torso_height"], label="torso height")
    ax[0].set_ylabel("m")
    ax[0].legend()
    ax[1].plot(t, log["roll"], label="roll")
    ax[1].plot(t, log["pitch"], label="pitch")
    ax[1].set_ylabel("rad")
    ax[1].legend()
    ax[2].plot(t, [x - cx[0] for x in cx], label=f"{label} x drift")
    ax[2].plot(t, [y - cy[0] for y in cy], label=f"{label} y drift")
    ax[2].plot(t, drift, "k--", label=f"{label} horizontal drift")
    ax[2].set_ylabel("m")
    ax[2].legend()
    ax[3].plot(t, log["right_fz"], label="right Fz")
    ax[3].plot(t, log["left_fz"], label="left Fz")
    if "dist_fx" in log:
        ax[3].plot(t, log["dist_fx"], label="push Fx")
        ax[3].plot(t, log["dist_fy"], label="push Fy")
    ax[3].set_ylabel("N")
    ax[3].set_xlabel("sim time (s)")
    ax[3].legend()
    for a in ax:
        a.grid(True, alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=80)


if __name__ == "__main__":
    main()
