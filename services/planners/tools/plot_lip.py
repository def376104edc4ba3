#!/usr/bin/python3
"""Plots a planner's LIP closed-loop run (tests/services/planners write <build>/planner_runs/).

  /usr/bin/python3 services/planners/tools/plot_lip.py <build>/planner_runs/wmg_walk OUT.png

Top: the CoM path, the applied CoP and the footholds seen from above. Bottom: CoM velocity.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main():
    stem, out = sys.argv[1], sys.argv[2]
    d = read(stem + ".csv")
    s = read(stem + "_steps.csv")
    fig, (a, b) = plt.subplots(2, 1, figsize=(9, 6.5))
    a.plot(d["px"], d["py"], "k-", lw=1, label="CoM")
    a.plot(d["cop_x"], d["cop_y"], ".", ms=1.5, color="tab:orange", label="CoP applied")
    for f, x, y in zip(s["foot"], s["x"], s["y"]):
        a.plot([x - 0.05, x + 0.085], [y, y], "-", lw=3, color="tab:blue" if f == 1 else "tab:red")
    a.set_aspect("equal")
    a.set_xlabel("x (m)")
    a.set_ylabel("y (m)")
    a.legend(fontsize=8)
    a.set_title(f"{stem.split('/')[-1]}: top view (feet: left blue, right red)", fontsize=10)
    b.plot(d["t"], d["vx"], label="v_x")
    b.plot(d["t"], d["vy"], label="v_y")
    pushed = [t for t, p in zip(d["t"], d["pushed"]) if p > 0]
    if pushed:
        b.axvspan(min(pushed), max(pushed), color="0.85")
    b.set_xlabel("t (s)")
    b.set_ylabel("CoM velocity (m/s)")
    b.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=100)


if __name__ == "__main__":
    main()
