#!/usr/bin/python3
"""The tolerance curve of the remote planner: runs the stack through deploy/launch.sh over a sweep
of link faults on the plan topic (one-way delay, Bernoulli and bursty loss, with and without delay
compensation) and reports the largest delay and loss survived, as a table and a plot.

usage: deploy/tolerance_curve.py [--scenario FILE] [--services plant,mpc,wbc] [--place SPEC]
           [--dds SPEC] [--domain ID] [--duration S] [--sim-duration S] [--delays MS,...] [--losses P,...]
           [--kinds bernoulli,bursty] [--burst-length N] [--grid] [--vx M/S] [--vx-from S]
           [--compensation-arg NAME=ARG] [--arg NAME=ARG]... [--at reader|writer]
           [--clock auto|sim|wall] [--seed N]
           [--out DIR] [--bin DIR]

Every point is one launch (the faults go in as --faults 'stride/locomotion_plan: {...}', read by
the service that owns the plan reader or writer, stride::bus::loadLinkFaults). Without --grid the
sweep is a cross: every delay at zero loss, every loss (of each kind) at zero delay, and every loss
at 20 ms; with --grid every delay x loss pair. With --compensation-arg (e.g.
"mpc=--delay-compensation={delay_s}": {delay_s} and {delay_ms} become the point's one-way delay)
each point runs again with that argument. --arg passes NAME=ARG to deploy/launch.sh for every run
(e.g. "wbc=--config=FILE"). A point survives when the
plant's summary says the run reached its duration without a fall. A point *walks* when it
survived, the whole-body controller never lost its plans (its "N plan losses" exit line: a stop on
its fallback stepper survives without walking, docs/reliability.md) and, with --vx, the mean
forward speed (from --vx-from s on) is within 15 % of it. Costs: the mean forward speed's error against --vx,
and the minimum torso height; in realtime the plant's real-time factor is reported too (judge a
realtime point only where it is near 1). The faults each service applied are read from
its $STRIDE_LOG_DIR/faults-<service>.json; a point whose faults no service reported is marked
"not applied" (the services do not wire the layer yet), so the table never claims a tolerance that
was not tested.

Outputs in --out (default logs/tolerance-<time>): points.csv, table.md, tolerance.png, and one log
folder per point. Exit 0 when every run could be judged, 1 otherwise, 2 on bad arguments.
"""
import argparse
import csv
import datetime
import glob
import json
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
TOPIC = "stride/locomotion_plan"


def die(message):
    print(f"tolerance_curve: error: {message}", file=sys.stderr)
    sys.exit(2)


def csv_floats(text, name):
    try:
        return [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        die(f"{name} '{text}': expected comma-separated numbers")


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--scenario", default=os.path.join(ROOT, "deploy/scenarios/stand_flat.yaml"))
    p.add_argument("--services", default="plant,mpc,wbc")
    p.add_argument("--place", default="", help="e.g. plant=a,wbc=a,mpc=b (emulated hosts, root)")
    p.add_argument("--dds", default="fast")
    p.add_argument("--domain", type=int, default=140, help="kRemote 140-149 by default")
    p.add_argument("--duration", type=float, default=0.0,
                   help="wall-clock cap per run in s (default: the scenario's own end + 30 s)")
    p.add_argument("--sim-duration", type=float, default=0.0,
                   help="sim seconds per run (the plant's --duration; default: the scenario's)")
    p.add_argument("--delays", default="0,10,20,30,40,50,60,70,80,90,100")
    p.add_argument("--losses", default="0,0.1,0.2,0.3,0.4,0.5")
    p.add_argument("--kinds", default="bernoulli,bursty")
    p.add_argument("--burst-length", type=float, default=4.0, help="mean burst (samples) of bursty loss")
    p.add_argument("--grid", action="store_true")
    p.add_argument("--vx", type=float, default=0.0, help="commanded forward speed, m/s")
    p.add_argument("--vx-from", type=float, default=1.0, help="sim time from which the speed is averaged, s")
    p.add_argument("--compensation-arg", default="",
                   help="NAME=ARG that turns delay compensation on ({delay_s}, {delay_ms}: the point's delay)")
    p.add_argument("--arg", action="append", default=[], help="NAME=ARG for deploy/launch.sh, every run")
    p.add_argument("--at", default="reader", choices=["reader", "writer"])
    p.add_argument("--clock", default="auto", choices=["auto", "sim", "wall"],
                   help="the delays' clock (auto: sim under a lockstep scenario, wall under a realtime one)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--out", default="")
    p.add_argument("--bin", default=os.environ.get("STRIDE_BIN_DIR", os.path.join(ROOT, "build/bin")))
    p.add_argument("--launch", default=os.path.join(HERE, "launch.sh"), help=argparse.SUPPRESS)
    p.add_argument("--replot", action="store_true", help="table and plot again from --out's points.csv")
    a = p.parse_args()
    a.delays = csv_floats(a.delays, "--delays")
    a.losses = csv_floats(a.losses, "--losses")
    a.kinds = [k for k in a.kinds.split(",") if k]
    for k in a.kinds:
        if k not in ("bernoulli", "bursty"):
            die(f"--kinds '{k}': expected bernoulli or bursty")
    for d in a.delays:
        if not 0 <= d <= 10000:
            die(f"--delays '{d}': expected milliseconds in [0, 10000]")
    for l in a.losses:
        if not 0 <= l < 1:
            die(f"--losses '{l}': expected a probability in [0, 1)")
    if a.compensation_arg and "=" not in a.compensation_arg:
        die(f"--compensation-arg '{a.compensation_arg}': expected NAME=ARG")
    if not os.path.isfile(a.scenario):
        die(f"--scenario: cannot read file '{a.scenario}'")
    if not a.out:
        a.out = os.path.join(ROOT, "logs", "tolerance-" + datetime.datetime.now().strftime("%Y%m%d-%H%M%S"))
    return a


def points(a):
    """(delay_ms, kind, loss) of the sweep, without repeats, in a stable order."""
    out = []
    if a.grid:
        for d in a.delays:
            for k in a.kinds:
                for l in a.losses:
                    out.append((d, k if l > 0 else "none", l))
    else:
        for d in a.delays:
            out.append((d, "none", 0.0))
        for base in (0.0, 20.0):
            for k in a.kinds:
                for l in a.losses:
                    if l > 0:
                        out.append((base, k, l))
    seen, unique = set(), []
    for p in out:
        if p not in seen:
            seen.add(p)
            unique.append(p)
    return unique


def fault_text(a, delay_ms, kind, loss):
    parts = [f"at: {a.at}", f"clock: {a.clock}", f"delay_ms: {delay_ms:g}", f"seed: {a.seed}"]
    if kind == "bernoulli":
        parts.append(f"loss: {loss:g}")
    elif kind == "bursty":
        parts.append(f"burst: {{loss: {loss:g}, length: {a.burst_length:g}}}")
    return f"{TOPIC}: {{{', '.join(parts)}}}"


def mean_forward_speed(csv_path, t_from=1.0):
    try:
        with open(csv_path) as f:
            rows = csv.DictReader(f)
            first = last = None
            for r in rows:
                t = float(r["time"])
                if t < t_from:
                    continue
                if first is None:
                    first = (t, float(r["base_x"]))
                last = (t, float(r["base_x"]))
    except (OSError, KeyError, ValueError):
        return None
    if not first or not last or last[0] - first[0] < 0.5:
        return None
    return (last[1] - first[1]) / (last[0] - first[0])


def run_point(a, index, delay_ms, kind, loss, compensation):
    name = f"{index:03d}_d{delay_ms:g}_{kind}{loss:g}" + ("_comp" if compensation else "")
    logs = os.path.join(a.out, name)
    cmd = [a.launch, "--bin", a.bin, "--services", a.services, "--dds", a.dds, "--domain",
           str(a.domain), "--scenario", a.scenario, "--logs", logs, "--grace", "3"]
    if a.duration > 0:
        cmd += ["--duration", f"{a.duration:g}"]
    if a.place:
        cmd += ["--place", a.place]
    if a.sim_duration > 0:
        cmd += ["--arg", f"plant=--duration={a.sim_duration:g}"]
    cmd += ["--faults", fault_text(a, delay_ms, kind, loss)]
    for extra in a.arg:
        cmd += ["--arg", extra]
    if compensation:
        cmd += ["--arg", a.compensation_arg.replace("{delay_s}", f"{delay_ms / 1000:g}")
                .replace("{delay_ms}", f"{delay_ms:g}")]
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    row = {"point": name, "delay_ms": delay_ms, "loss_kind": kind, "loss": loss,
           "compensation": "on" if compensation else "off", "launch_status": proc.returncode}
    summaries = glob.glob(os.path.join(logs, "*_summary.json"))
    summary = None
    if summaries:
        with open(summaries[0]) as f:
            summary = json.load(f)
    applied = {"offered": 0, "delivered": 0, "dropped": 0}
    for path in glob.glob(os.path.join(logs, "faults-*.json")):
        with open(path) as f:
            report = json.load(f)
        for link in report.get("links", []):
            c = link.get("counters", {})
            if (link.get("spec") or {}).get("topic") != TOPIC:
                continue
            applied["offered"] += c.get("offered", 0)
            applied["delivered"] += c.get("delivered", 0)
            applied["dropped"] += c.get("dropped_loss", 0) + c.get("dropped_burst", 0) + c.get("dropped_overflow", 0)
    row["faults_applied"] = "yes" if applied["offered"] > 0 else "not applied"
    losses = ""
    try:
        with open(os.path.join(logs, "wbc.log")) as f:
            m = re.findall(r"(\d+) plan losses", f.read())
            losses = int(m[-1]) if m else ""
    except OSError:
        pass
    row["plan_losses"] = losses
    row["plans_offered"] = applied["offered"]
    row["plans_dropped"] = applied["dropped"]
    if summary is None:
        row.update(judged="no", survived="", walked="", end_reason="no plant summary", fell="",
                   sim_time_s="", real_time_factor="",
                   min_torso_height_m="", vx_mean="", vx_error="", foot_error_median_m="",
                   foot_error_max_m="", off_time_touchdowns="", max_pitch_rad="")
        tail = "\n".join(proc.stdout.strip().splitlines()[-3:])
        print(f"  {name}: no plant summary (launch exit {proc.returncode}): {tail}", file=sys.stderr)
        return row
    vx = mean_forward_speed(summary.get("csv", ""), a.vx_from)
    gait = summary.get("gait") or {}
    ended_ok = summary.get("end_reason") == "duration"
    survived = ended_ok and not summary.get("fell")
    tracks = a.vx == 0 or (vx is not None and abs(vx - a.vx) <= 0.15 * abs(a.vx))
    row.update(judged="yes", survived="yes" if survived else "no",
               walked="yes" if survived and losses == 0 and tracks else "no",
               end_reason=summary.get("end_reason"), fell=summary.get("fell"),
               sim_time_s=round(summary.get("sim_time_s") or 0.0, 3),
               real_time_factor=round(summary.get("real_time_factor") or 0.0, 3),
               min_torso_height_m=round(summary.get("min_torso_height_m") or 0.0, 4),
               vx_mean="" if vx is None else round(vx, 4),
               vx_error="" if vx is None else round(abs(vx - a.vx), 4),
               foot_error_median_m=round(gait.get("median_foot_placement_error_m") or 0.0, 4),
               foot_error_max_m=round(gait.get("max_foot_placement_error_m") or 0.0, 4),
               off_time_touchdowns=sum(gait.get(k) or 0 for k in
                                       ("early_touchdowns", "late_touchdowns", "forced_touchdowns")),
               max_pitch_rad=round(summary.get("max_abs_pitch_after_1s_rad") or 0.0, 4))
    return row


def largest(rows, key, where, col="survived"):
    """The largest value up to which every run survived (or walked: col; the first failure ends
    the curve)."""
    pts = sorted((r[key], r[col]) for r in rows if where(r) and r["judged"] == "yes")
    if not pts:
        return "no point with its faults applied"
    best = None
    for v, survived in pts:
        if survived != "yes":
            break
        best = v
    return "none" if best is None else f"{best:g}"


def write_outputs(a, rows):
    fields = list(rows[0].keys())
    with open(os.path.join(a.out, "points.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    lines = ["| delay ms | loss | kind | compensation | faults | survived | end | min torso m | vx error m/s "
             "| plans dropped | plan losses | walked | vx m/s | foot error median/max m | off-time touchdowns "
             "| max pitch rad | real-time factor |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['delay_ms']:g} | {r['loss']:g} | {r['loss_kind']} | {r['compensation']} | "
                     f"{r['faults_applied']} | {r['survived']} | {r['end_reason']} | "
                     f"{r['min_torso_height_m']} | {r['vx_error']} | {r['plans_dropped']} of {r['plans_offered']} | "
                     f"{r['plan_losses']} | {r['walked']} | {r['vx_mean']} | "
                     f"{r['foot_error_median_m']}/{r['foot_error_max_m']} | {r['off_time_touchdowns']} | "
                     f"{r['max_pitch_rad']} | {r['real_time_factor']} |")
    lines.append("")
    for comp in sorted({r["compensation"] for r in rows}):
        sub = [r for r in rows if r["compensation"] == comp and r["faults_applied"] == "yes"]
        for col in ("survived", "walked"):
            lines.append(f"compensation {comp}: largest delay {col} at zero loss: "
                         f"{largest(sub, 'delay_ms', lambda r: r['loss'] == 0, col)} (ms)")
            for k in a.kinds:
                for base, at in ((0.0, "zero delay"), (20.0, "20 ms")):
                    lines.append(f"compensation {comp}: largest {k} loss {col} at {at}: "
                                 f"{largest(sub, 'loss', lambda r, k=k, b=base: r['loss_kind'] == k and r['delay_ms'] == b, col)}")
        goal = [r for r in sub if r["delay_ms"] == 20 and r["loss"] == 0.1 and r["loss_kind"] == "bernoulli"]
        lines.append(f"compensation {comp}: goal 20 ms one-way with 10 % loss: "
                     + (f"{goal[0]['survived']} (walked: {goal[0]['walked']})" if goal
                        else "not run, or faults not applied"))
    not_applied = sum(r["faults_applied"] != "yes" for r in rows)
    if not_applied:
        lines.append(f"{not_applied} of {len(rows)} points had no fault report: their faults were not applied, "
                     "and they say nothing about tolerance.")
    with open(os.path.join(a.out, "table.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    plot(a, rows)


def plot(a, rows):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("tolerance_curve: matplotlib is missing (python3-matplotlib): no plot", file=sys.stderr)
        return
    comps = sorted({r["compensation"] for r in rows})
    kinds = [k for k in a.kinds if any(r["loss_kind"] == k for r in rows)]
    # the walk's cost: its forward speed against --vx; stepping in place: the minimum torso height
    metric, metric_label = (("vx_mean", "mean forward speed (m/s)") if a.vx
                            else ("min_torso_height_m", "minimum torso height (m)"))
    fig, axes = plt.subplots(1, 2 + len(kinds), figsize=(4.6 * (2 + len(kinds)), 4.2), squeeze=False)

    def mark(ax, x, y, r):
        if r["faults_applied"] != "yes" or r["judged"] != "yes":
            ax.plot(x, y, "s", color="tab:gray")
        elif r["survived"] != "yes":
            ax.plot(x, y, "x", color="tab:red", markersize=9, mew=2)
        elif r["walked"] != "yes":
            ax.plot(x, y, "^", color="tab:orange")
        else:
            ax.plot(x, y, "o", color="tab:green")

    def val(r, key):
        v = r.get(key)
        return float(v) if v not in ("", None) else float("nan")

    for comp in comps:
        ls = "-" if comp == "off" else "--"
        color = "k" if comp == "off" else "tab:blue"
        sub = [r for r in rows if r["compensation"] == comp]
        dl = sorted((r for r in sub if r["loss"] == 0), key=lambda r: r["delay_ms"])
        for ax, key in ((axes[0][0], metric), (axes[0][1], "foot_error_median_m")):
            # no steps (standing), no placement error: left out of the log axis
            pts = [r for r in dl if key != "foot_error_median_m" or val(r, key) > 0]
            ax.plot([r["delay_ms"] for r in pts], [val(r, key) for r in pts], ls, color=color,
                    label=f"compensation {comp}")
            for r in pts:
                mark(ax, r["delay_ms"], val(r, key), r)
        for i, k in enumerate(kinds):
            ax = axes[0][2 + i]
            for base, mk in ((0.0, ls), (20.0, ls + ".")):
                pts = sorted((r for r in sub if r["delay_ms"] == base and (r["loss_kind"] == k or r["loss"] == 0)),
                             key=lambda r: r["loss"])
                if len(pts) < 2:
                    continue
                ax.plot([100 * r["loss"] for r in pts], [val(r, metric) for r in pts], mk, color=color,
                        label=f"{base:g} ms, compensation {comp}")
                for r in pts:
                    mark(ax, 100 * r["loss"], val(r, metric), r)
    if a.vx:
        for ax in (axes[0][0], *axes[0][2:]):
            ax.axhline(a.vx, color="tab:green", lw=0.8, alpha=0.5)
            ax.axhspan(0.85 * a.vx, 1.15 * a.vx, color="tab:green", alpha=0.07)
    axes[0][0].set_xlabel("one-way plan delay (ms), no loss")
    axes[0][0].set_ylabel(metric_label)
    axes[0][1].set_xlabel("one-way plan delay (ms), no loss")
    axes[0][1].set_ylabel("median foot placement error (m), log")
    axes[0][1].set_yscale("log")
    for i, k in enumerate(kinds):
        axes[0][2 + i].set_xlabel(f"{k} plan loss (%)" + (f", mean burst {a.burst_length:g}" if k == "bursty" else ""))
        axes[0][2 + i].set_ylabel(metric_label)
    for ax in axes[0]:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"plan-link tolerance, {os.path.basename(a.scenario)}: o walked, ^ survived without walking "
                 "(plans lost or speed off by > 15 %), x fell, grey: faults not applied", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "tolerance.png"), dpi=110)


def replot(a):
    """--replot DIR: the table and plot again from DIR/points.csv (no runs)."""
    with open(os.path.join(a.out, "points.csv")) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        r["delay_ms"] = float(r["delay_ms"])
        r["loss"] = float(r["loss"])
    write_outputs(a, rows)


def main():
    a = parse_args()
    if a.replot:
        replot(a)
        return 0
    os.makedirs(a.out, exist_ok=True)
    comps = [False] + ([True] if a.compensation_arg else [])
    rows = []
    pts = points(a)
    print(f"tolerance_curve: {len(pts) * len(comps)} runs into {a.out}", file=sys.stderr)
    for comp in comps:
        for d, k, l in pts:
            row = run_point(a, len(rows), d, k, l, comp)
            print(f"  {row['point']}: survived {row['survived'] or '?'}, faults {row['faults_applied']}, "
                  f"end {row['end_reason']}", file=sys.stderr)
            rows.append(row)
    write_outputs(a, rows)
    return 0 if all(r["judged"] == "yes" for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
