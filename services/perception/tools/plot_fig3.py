#!/usr/bin/env python3
"""The paper's Fig. 3 from a walking run's plant logs (stride-sim --log-dir DIR, or the plant's
--log-dir of a deploy/launch.sh run): (a) the swing time of every step and the terrain height at
its touchdown against the distance walked, with the planned foothold height (the MPC's plane);
(b) the commanded and the measured forward velocity against time.

  /usr/bin/python3 services/perception/tools/plot_fig3.py DIR OUT.png [--title TEXT]

DIR holds <name>_summary.json, <name>.csv and <name>_touchdowns.csv. The terrain under each
touchdown is planned_z + terrain_minus_plan (the plant's true terrain at the actual foothold).
"""
import argparse
import csv
import glob
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("out")
    ap.add_argument("--title", default="")
    ap.add_argument("--t-st", type=float, default=0.38, help="the nominal stance time T_st, s")
    a = ap.parse_args()
    summaries = glob.glob(os.path.join(a.dir, "*_summary.json"))
    if not summaries:
        raise SystemExit(f"plot_fig3: no *_summary.json in {a.dir}")
    base = summaries[0][: -len("_summary.json")]
    summary = json.load(open(summaries[0]))
    log = read(base + ".csv")
    steps = [r for r in read(base + "_touchdowns.csv") if r["kind"] != "forced"]

    fig, (ax, bx) = plt.subplots(2, 1, figsize=(9, 7))
    # (a) swing time and terrain height at touchdown against distance
    colors = {"on_time": "tab:blue", "early": "tab:green", "late": "tab:red"}
    x = [float(r["actual_x"]) for r in steps]
    swing = [float(r["swing_time"]) for r in steps]
    for kind, c in colors.items():
        pts = [(xi, s) for xi, s, r in zip(x, swing, steps) if r["kind"] == kind]
        if pts:
            ax.scatter(*zip(*pts), color=c, s=18, label=f"swing time, {kind.replace('_', ' ')}")
    ax.axhline(a.t_st, color="k", ls=":", lw=1, label="T_st")
    ax.set_xlabel("x at touchdown [m]")
    ax.set_ylabel("swing time [s]")
    hx = ax.twinx()
    terrain = [float(r["planned_z"]) + float(r["terrain_minus_plan"]) for r in steps]
    planned = [float(r["planned_z"]) for r in steps]
    order = sorted(range(len(x)), key=lambda i: x[i])
    hx.plot([x[i] for i in order], [terrain[i] for i in order], color="tab:brown", lw=1,
            marker=".", label="terrain at the touchdown")
    hx.plot([x[i] for i in order], [planned[i] for i in order], color="tab:gray", lw=0,
            marker="x", ms=4, label="planned foothold height")
    hx.set_ylabel("height [m]")
    lines = ax.get_legend_handles_labels()
    more = hx.get_legend_handles_labels()
    ax.legend(lines[0] + more[0], lines[1] + more[1], fontsize=7, loc="upper right", ncol=2)
    ax.set_title("(a) swing time and terrain height against distance", fontsize=10)
    ax.grid(alpha=0.3)
    # (b) commanded and measured forward velocity (world x; the log's base velocity is in the
    # base frame, so differentiate base_x over 0.1 s)
    t = [float(r["time"]) for r in log]
    px = [float(r["base_x"]) for r in log]
    k = max(1, int(round(0.1 / max(t[1] - t[0], 1e-6))))
    tv = [t[i] for i in range(k, len(t))]
    vx = [(px[i] - px[i - k]) / (t[i] - t[i - k]) for i in range(k, len(t))]
    bx.plot(tv, vx, lw=1, label="measured (base, 0.1 s difference)")
    scenario = summary.get("source", "")
    commanded = None
    if scenario and os.path.exists(scenario):
        import yaml

        cmds = yaml.safe_load(open(scenario)).get("velocity_commands", [])
        if cmds:
            ct, cv = [], []
            for c in cmds:
                if ct:
                    ct.append(float(c["time"]))
                    cv.append(cv[-1])
                ct.append(float(c["time"]))
                cv.append(float(c.get("vx", 0.0)))
            ct.append(t[-1])
            cv.append(cv[-1])
            commanded = (ct, cv)
    if commanded:
        bx.plot(*commanded, color="k", ls="--", lw=1, label="commanded")
    w = summary.get("velocity", {})
    if w:
        achieved = w["achieved_vx_vy_yaw_rate"][0]
        t0, t1 = w["window_s"]
        bx.plot([t0, t1], [achieved, achieved], color="tab:orange", lw=2,
                label=f"mean {achieved:.3f} m/s over {t0:.0f}-{t1:.0f} s")
    bx.set_xlabel("sim time [s]")
    bx.set_ylabel("forward velocity [m/s]")
    bx.legend(fontsize=7, loc="lower right")
    bx.set_title("(b) commanded and measured forward velocity", fontsize=10)
    bx.grid(alpha=0.3)
    title = a.title or summary.get("scenario", "")
    fell = summary.get("fell")
    fig.suptitle(f"{title}{'  (FELL)' if fell else ''}", fontsize=11)
    fig.tight_layout()
    fig.savefig(a.out, dpi=100)
    print(f"plot_fig3: {a.out}")


if __name__ == "__main__":
    main()
