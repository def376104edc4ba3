#!/usr/bin/env python3
"""Plots a stride-perception-walk run: the terrain under the path with the fused map and the
stance and landing planes (short tangent segments), and the normal and height errors of the
estimate and of the plain least-squares plane along the path.

  /usr/bin/python3 services/perception/tools/plot_walk.py DIR OUT.png [--title TEXT]
"""
import argparse
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def angle_deg(a, b):
    d = sum(x * y for x, y in zip(a, b))
    return math.degrees(math.acos(max(-1.0, min(1.0, d))))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("out")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    planes = read(os.path.join(a.dir, "planes.csv"))
    cells = read(os.path.join(a.dir, "map.csv"))
    profile = read(os.path.join(a.dir, "profile.csv"))
    fig, (ax0, ax1, ax2, ax3) = plt.subplots(4, 1, figsize=(11, 12), sharex=True,
                                             gridspec_kw={"height_ratios": [2, 1, 1, 1.3]})
    ax0.plot([float(p["x"]) for p in profile], [1e3 * float(p["h"]) for p in profile], "k-",
             lw=1.0, label="terrain (analytic)")
    # map cells near the right foot's line (the map keeps the last 2.56 m)
    y0 = float(planes[0]["cy"]) if planes else 0.0
    near = [c for c in cells if abs(float(c["y"]) - y0) < 0.03]
    ax0.plot([float(c["x"]) for c in near], [1e3 * float(c["h"]) for c in near], ".",
             color="0.6", ms=2, label="fused map cells (|y - y_foot| < 3 cm, end of run)")
    # one segment per region and step: the last estimate before the region changed
    last = {}
    for p in planes:
        last[(p["role"], p["cx"], p["cy"])] = p
    for (role, _, _), p in last.items():
        cx, h = float(p["cx"]), float(p["h"])
        nx, nz = float(p["nx"]), float(p["nz"])
        dx = 0.08
        col = "tab:blue" if role == "stance" else "tab:red"
        ax0.plot([cx - dx, cx + dx], [1e3 * (h + nx / nz * dx), 1e3 * (h - nx / nz * dx)], "-",
                 color=col, lw=2)
        hp, nxp, nzp = float(p["h_plain"]), float(p["nx_plain"]), float(p["nz_plain"])
        ax0.plot([cx - dx, cx + dx], [1e3 * (hp + nxp / nzp * dx), 1e3 * (hp - nxp / nzp * dx)],
                 ":", color="tab:green", lw=1.5)
    ax0.plot([], [], "-", color="tab:blue", lw=2, label="stance plane (estimate)")
    ax0.plot([], [], "-", color="tab:red", lw=2, label="landing plane (estimate)")
    ax0.plot([], [], ":", color="tab:green", lw=1.5, label="plain least-squares plane, ±0.12 m")
    ax0.set_ylabel("height (mm)")
    ax0.legend(loc="upper right", fontsize=8)
    ax0.set_title(a.title or "stride-perception-walk: %s" % a.dir)
    for role, col in (("stance", "tab:blue"), ("landing", "tab:red")):
        rows = [p for p in planes if p["role"] == role]
        xs = [float(p["cx"]) for p in rows]
        n_est = [angle_deg([float(p["nx"]), float(p["ny"]), float(p["nz"])],
                           [float(p["nx_true"]), float(p["ny_true"]), float(p["nz_true"])])
                 for p in rows]
        n_pl = [angle_deg([float(p["nx_plain"]), float(p["ny_plain"]), float(p["nz_plain"])],
                          [float(p["nx_true"]), float(p["ny_true"]), float(p["nz_true"])])
                for p in rows]
        ax1.plot(xs, n_est, ".", color=col, ms=3, label=role + " (estimate)")
        ax1.plot(xs, n_pl, "x", color="0.55" if role == "stance" else "0.8", ms=3,
                 label=role + " (plain plane)")
        ax2.plot(xs, [1e3 * (float(p["h"]) - float(p["h_true"])) for p in rows], ".", color=col,
                 ms=3, label=role + " (estimate)")
        ax2.plot(xs, [1e3 * (float(p["h_plain"]) - float(p["h_true"])) for p in rows], "x",
                 color="0.55" if role == "stance" else "0.8", ms=3, label=role + " (plain plane)")
    ax1.set_ylabel("normal error (deg)")
    ax1.legend(loc="upper right", fontsize=7, ncol=2)
    ax2.axhline(0.0, color="k", lw=0.5)
    ax2.set_ylabel("height error at foothold (mm)")
    ax3.set_xlabel("x (m)")
    ax2.legend(loc="upper right", fontsize=7, ncol=2)
    # top view of the map at the end: known cells by height; white is unknown (never measured)
    sc = ax3.scatter([float(c["x"]) for c in cells], [float(c["y"]) for c in cells],
                     c=[1e3 * float(c["h"]) for c in cells], s=2, marker="s", cmap="viridis")
    fig.colorbar(sc, ax=ax3, label="fused height (mm)", pad=0.01)
    ax3.set_ylabel("y (m)")
    ax3.set_title("map window at the end (%d known cells; white: unknown)" % len(cells), fontsize=9)
    ax3.set_aspect("equal", adjustable="datalim")
    fig.tight_layout()
    fig.savefig(a.out, dpi=80)


if __name__ == "__main__":
    main()
