#!/usr/bin/python3
"""Figs. 2, 4 and 5 of the paper from a stride-campaign folder, as PNG (matplotlib from Debian).

  /usr/bin/python3 experiments/campaign/campaign_figures.py CAMPAIGN_DIR

Fig. 2: side view of the torso (a segment from the base along its z axis) every 0.25 s under the
paper's push, one panel per controller ("stride-campaign push" runs). Fig. 4: torso pitch and
torso height against time for the same runs. Fig. 5: the recoverable regions in (F_x, tau_y)
("stride-campaign region"), the tau_y = 0 line and the cross at (-50, 20); grid runs, when there
are any, as survived/fell markers. Figures whose data are missing are skipped with a message.
"""

import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = {"tsc": "tab:gray", "mpc": "tab:red", "wmg": "tab:green", "hlip": "tab:blue"}
LABELS = {"tsc": "TSC alone", "mpc": "MPC", "wmg": "WMG", "hlip": "H-LIP (LIP)"}
ORDER = ["mpc", "wmg", "hlip", "tsc"]


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}


def push_runs(out):
    path = os.path.join(out, "push_paper.json")
    if not os.path.exists(path):
        return []
    with open(path) as f:
        runs = json.load(f)
    runs = [r for r in runs if r.get("csv") and os.path.exists(r["csv"])]
    return sorted(runs, key=lambda r: ORDER.index(r["controller"]) if r["controller"] in ORDER else 9)


def shade_push(ax, r):
    ax.axvspan(r["push_start"], r["push_start"] + r["push_duration"], color="0.9", zorder=0)


def body_z(w, x, y, z):
    # third column of R(q): the torso's z axis in the world
    return (2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y))


def fig2(out, runs):
    fig, axes = plt.subplots(1, len(runs), figsize=(max(6.5, 3.6 * len(runs) + 1.0), 3.6),
                             squeeze=False, sharey=True, constrained_layout=True)
    data = [read_csv(r["csv"]) for r in runs]
    # one scale for every panel: the widest excursion of any run
    x_lo = min(min(d["base_x"]) for d in data) - 0.4
    x_hi = max(max(d["base_x"]) for d in data) + 0.4
    for ax, r, d in zip(axes[0], runs, data):
        t = d["time"]
        last = -1.0
        cmap = plt.get_cmap("viridis")
        for i, ti in enumerate(t):
            if ti - last < 0.25 - 1e-9:
                continue
            last = ti
            zx, _, zz = body_z(d["quat_w"][i], d["quat_x"][i], d["quat_y"][i], d["quat_z"][i])
            x0, z0 = d["base_x"][i], d["base_z"][i]
            ax.plot([x0, x0 + 0.35 * zx], [z0, z0 + 0.35 * zz], color=cmap(ti / max(t[-1], 1e-9)),
                    lw=2.5 if r["push_start"] <= ti < r["push_start"] + r["push_duration"] else 1.2)
            ax.plot([x0], [z0], "o", ms=2, color="k")
        ax.axhline(r["fall_height"], color="k", ls=":", lw=0.8)
        ax.set_xlim(x_lo, x_hi)
        ax.set_ylim(0.0, 1.05)
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel("x (m)")
        verdict = "survives" if r.get("survived") else f"falls at {r.get('fall_time_s') or 0:.2f} s"
        ax.set_title(f"{LABELS.get(r['controller'], r['controller'])}: {verdict}", fontsize=10)
    axes[0][0].set_ylabel("z (m)")
    sm = plt.cm.ScalarMappable(cmap="viridis", norm=plt.Normalize(0, runs[0]["end"]))
    fig.colorbar(sm, ax=axes[0].tolist(), label="t (s)", shrink=0.8)
    fig.suptitle("Fig. 2: the torso every 0.25 s under F_x = -50 N, tau_y = 20 N m\n"
                 "(side view; bold while the push acts; dotted: the 0.3 m fall height)", fontsize=9)
    path = os.path.join(out, "fig2_push_snapshots.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def fig4(out, runs):
    fig, (a, b) = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    for r in runs:
        d = read_csv(r["csv"])
        c = COLORS.get(r["controller"], "k")
        lab = LABELS.get(r["controller"], r["controller"])
        a.plot(d["time"], d["pitch"], color=c, label=lab)
        b.plot(d["time"], d["torso_height"], color=c, label=lab + " torso")
        if "com_z" in d:
            b.plot(d["time"], d["com_z"], color=c, ls="--", lw=0.9)
    shade_push(a, runs[0])
    shade_push(b, runs[0])
    a.axhline(1.3, color="k", ls=":", lw=0.8)
    a.text(0.05, 1.32, "1.3 rad (the paper's falls)", fontsize=8)
    b.axhline(runs[0]["fall_height"], color="k", ls="--", lw=0.8)
    b.text(0.05, runs[0]["fall_height"] + 0.01, "fall: torso below 0.3 m", fontsize=8)
    a.set_ylabel("torso pitch (rad)")
    b.set_ylabel("torso (solid) and CoM (dashed) height (m)")
    b.set_xlabel("t (s)")
    a.legend(fontsize=8)
    a.set_title("Fig. 4: F_x = -50 N, tau_y = 20 N m from 1.0 s for 2.5 s (shaded)", fontsize=10)
    fig.tight_layout()
    path = os.path.join(out, "fig4_pitch_height.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def fig5(out):
    spath = os.path.join(out, "region_summary.json")
    grid = []
    tpath = os.path.join(out, "results.csv")
    if os.path.exists(tpath):
        with open(tpath) as f:
            grid = [r for r in csv.DictReader(f) if r["status"] == "ok"]
    if not os.path.exists(spath) and not grid:
        return None
    fig, ax = plt.subplots(figsize=(6.5, 5))
    if os.path.exists(spath):
        with open(spath) as f:
            summaries = json.load(f)["summaries"]
        for s in summaries:
            pts = [(r["fx"], r["tau"]) for r in s["rays"] if "fx" in r]
            if not pts:
                continue
            c = COLORS.get(s["controller"], "k")
            xs, ys = zip(*(pts + pts[:1]))
            ax.fill(xs, ys, color=c, alpha=0.15)
            ax.plot(xs, ys, color=c, lw=1.5,
                    label=f"{LABELS.get(s['controller'], s['controller'])}: {s['area_N_Nm']:.0f} N·N m")
    for r in grid:
        c = COLORS.get(r["controller"], "k")
        ok = r["survived"] == "True"
        ax.plot(float(r["fx"]), float(r["tau"]), "o" if ok else "x", color=c, ms=3,
                mfc=c if ok else "none", alpha=0.6)
    ax.axhline(0.0, color="k", ls="--", lw=0.8)
    ax.plot([-50], [20], "x", color="red", ms=12, mew=2.5, label="(-50 N, 20 N m)")
    ax.set_xlabel("F_x (N)")
    ax.set_ylabel("tau_y (N m)")
    ax.legend(fontsize=8, loc="upper right")
    ax.set_title("Fig. 5: recoverable region (boundary by bisection along rays; o survived, x fell)",
                 fontsize=9)
    fig.tight_layout()
    path = os.path.join(out, "fig5_region.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out = sys.argv[1]
    made = []
    runs = push_runs(out)
    if runs:
        made += [fig2(out, runs), fig4(out, runs)]
    else:
        print(f"campaign_figures: no push runs with logs in {out} (stride-campaign push): "
              "Figs. 2 and 4 skipped", file=sys.stderr)
    p5 = fig5(out)
    if p5:
        made.append(p5)
    else:
        print(f"campaign_figures: no region or grid results in {out}: Fig. 5 skipped", file=sys.stderr)
    for p in made:
        print(p)
    return 0 if made else 1


if __name__ == "__main__":
    sys.exit(main())
