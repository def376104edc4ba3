#!/usr/bin/python3
"""Plots closed-loop SRBM runs written by the MPC tests (<build>/mpc_runs/<name>.csv).

usage: /usr/bin/python3 services/mpc/tools/plot_srb.py <build>/mpc_runs [names...]
Writes <name>.png next to each CSV: pitch/roll, CoM height, velocity vs command, footsteps in the
plane, and the stance-foot force and moment.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in (rows[0].keys() if rows else [])}


def read_meta(path):
    meta = {}
    if os.path.exists(path):
        for line in open(path):
            key, _, value = line.strip().partition(" ")
            meta[key] = value
    return meta


def shade_disturbance(ax, d):
    t, flag = d["t"], d["disturbed"]
    start = None
    for ti, fi in zip(t, flag):
        if fi and start is None:
            start = ti
        if not fi and start is not None:
            ax.axvspan(start, ti, color="orange", alpha=0.2)
            start = None
    if start is not None:
        ax.axvspan(start, t[-1], color="orange", alpha=0.2)


def plot(run_dir, name):
    d = read_csv(os.path.join(run_dir, name + ".csv"))
    steps = read_csv(os.path.join(run_dir, name + "_steps.csv"))
    meta = read_meta(os.path.join(run_dir, name + "_meta.txt"))
    t = d["t"]
    fig, ax = plt.subplots(3, 2, figsize=(13, 11))
    title = name
    if meta.get("fell") == "1":
        title += "  (FELL at t = %s s: %s)" % (meta.get("fall_time"), meta.get("fall_reason"))
    fig.suptitle(title)

    a = ax[0][0]
    a.plot(t, [math.degrees(v) for v in d["pitch"]], label="pitch")
    a.plot(t, [math.degrees(v) for v in d["roll"]], label="roll")
    a.set_ylabel("torso angle [deg]")
    a.legend()
    shade_disturbance(a, d)

    a = ax[0][1]
    height = [pz - cz for pz, cz in zip(d["pz"], d["cz"])]
    a.plot(t, height, label="CoM height above stance foot")
    a.axhline(0.3, color="r", ls="--", label="fall threshold")
    a.set_ylabel("height [m]")
    a.set_ylim(0.0, max(height) + 0.1)
    a.legend()
    shade_disturbance(a, d)

    a = ax[1][0]
    fwd, lat = [], []
    for vx, vy, yaw in zip(d["vx"], d["vy"], d["yaw"]):
        fwd.append(math.cos(yaw) * vx + math.sin(yaw) * vy)
        lat.append(-math.sin(yaw) * vx + math.cos(yaw) * vy)
    a.plot(t, fwd, label="v forward")
    a.plot(t, lat, label="v lateral", alpha=0.7)
    a.plot(t, d["cmd_vx"], "k--", label="cmd vx")
    a.plot(t, d["cmd_vy"], "k:", label="cmd vy")
    a.plot(t, d["dyaw"], label="yaw rate", alpha=0.7)
    a.set_ylabel("velocity [m/s], [rad/s]")
    a.legend(fontsize=8)
    shade_disturbance(a, d)

    a = ax[1][1]
    a.plot(d["px"], d["py"], "k-", lw=0.8, label="CoM")
    if steps:
        for foot, color, label in ((0, "tab:red", "right foot"), (1, "tab:blue", "left foot")):
            xs = [x for x, f in zip(steps["x"], steps["foot"]) if int(f) == foot]
            ys = [y for y, f in zip(steps["y"], steps["foot"]) if int(f) == foot]
            a.plot(xs, ys, "o", color=color, ms=4, label=label)
        a.plot(steps["ref_x"], steps["ref_y"], "x", color="gray", ms=4, label="c^d (reference)")
    a.set_aspect("equal", adjustable="datalim")
    a.set_xlabel("x [m]")
    a.set_ylabel("y [m]")
    a.legend(fontsize=8)

    a = ax[2][0]
    a.plot(t, d["Fx"], label="Fx")
    a.plot(t, d["Fy"], label="Fy")
    a.plot(t, d["Fz"], label="Fz")
    a.set_ylabel("force [N]")
    a.set_xlabel("t [s]")
    a.legend()
    shade_disturbance(a, d)

    a = ax[2][1]
    a.plot(t, d["mx"], label="mx")
    a.plot(t, d["my"], label="my")
    a.plot(t, d["mz"], label="mz")
    a.set_ylabel("moment about c [N m]")
    a.set_xlabel("t [s]")
    a.legend()
    shade_disturbance(a, d)

    fig.tight_layout()
    out = os.path.join(run_dir, name + ".png")
    fig.savefig(out, dpi=80)
    plt.close(fig)
    return out


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    run_dir = sys.argv[1]
    names = sys.argv[2:] or sorted(
        f[:-4] for f in os.listdir(run_dir)
        if f.endswith(".csv") and not f.endswith("_steps.csv"))
    for name in names:
        print(plot(run_dir, name))
    return 0


if __name__ == "__main__":
    sys.exit(main())
