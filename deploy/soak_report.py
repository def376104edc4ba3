#!/usr/bin/python3
"""The plot and the verdict of a soak run (deploy/soak.sh; docs/reliability.md "The soak").

    deploy/soak_report.py DIR [--warmup-min W] [--launch-status S]

Reads DIR/rss.csv, DIR/load.csv, DIR/health.jsonl (ServiceHealth samples as stride-topic echo
prints them) and the plant's summary in DIR/run; writes DIR/soak.png and DIR/verdict.txt.
Criteria (soak.sh's header): per process, the least-squares RSS slope after the warm-up below
64 kB/min and its rise under 1 MB; per service, the deadline misses per minute of the last half
after the warm-up at most 1.5 x the first half's + 60.
"""
import argparse
import csv
import glob
import json
import os
import sys

RSS_SLOPE_KB_PER_MIN = 64.0
RSS_RISE_KB = 1024.0
MISS_FACTOR, MISS_ALLOWANCE = 1.5, 60.0


def slope(xs, ys):
    n = len(xs)
    if n < 2:
        return 0.0
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else 0.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--warmup-min", type=float, default=2.0)
    ap.add_argument("--launch-status", type=int, default=0)
    a = ap.parse_args()
    d = a.dir

    rss = {}  # service -> [(t_min, kB, pid)]
    with open(os.path.join(d, "rss.csv")) as f:
        for r in csv.DictReader(f):
            rss.setdefault(r["service"], []).append(
                (float(r["t_s"]) / 60.0, float(r["rss_kb"]), r["pid"]))
    load = []
    with open(os.path.join(d, "load.csv")) as f:
        load = [(float(r["t_s"]) / 60.0, float(r["load1"])) for r in csv.DictReader(f)]
    misses = {}  # service -> [(t_min, cumulative deadline_missed)]
    modes = {}
    samples = []
    with open(os.path.join(d, "health.jsonl")) as f:
        for line in f:
            try:
                samples.append(json.loads(line))
            except json.JSONDecodeError:
                continue
    # the time axis: the writers' wall clock (steady), from the first sample (the launch's start,
    # within a second of the RSS sampler's)
    t0 = min((h.get("header", {}).get("wall_time_ns", 0) for h in samples), default=0)
    for h in samples:
        svc = h.get("service")
        t = (h.get("header", {}).get("wall_time_ns", 0) - t0) / 1e9 / 60.0
        if svc:
            misses.setdefault(svc, []).append((t, float(h.get("deadline_missed", 0))))
            modes.setdefault(svc, {}).setdefault(str(h.get("mode")), 0)
            modes[svc][str(h.get("mode"))] += 1
    summaries = glob.glob(os.path.join(d, "run", "*_summary.json"))
    summary = json.load(open(summaries[0])) if summaries else {}
    end_min = max((p[0] for v in rss.values() for p in v), default=0.0)

    lines, ok = [], True
    lines.append(f"soak {d}: {end_min:.1f} min sampled; launcher exit status {a.launch_status}")
    if summary:
        lines.append(
            f"plant: sim {summary.get('sim_time_s', 0):.1f} s, real-time factor "
            f"{summary.get('real_time_factor', 0):.3f}, fell {summary.get('fell')} "
            f"(at {summary.get('fall_time_s')} s), steps {summary.get('gait', {}).get('steps')}, "
            f"final base drift {summary.get('final_base_drift_m', 0):.1f} m, deadline misses "
            f"{summary.get('deadline_misses')}")
    if load:
        ls = [v for _, v in load]
        lines.append(f"load average (1 min) during the soak: min {min(ls):.1f}, mean "
                     f"{sum(ls) / len(ls):.1f}, max {max(ls):.1f}")
    lines.append(f"memory (after the {a.warmup_min:g} min warm-up; criterion: slope < "
                 f"{RSS_SLOPE_KB_PER_MIN:g} kB/min and rise < {RSS_RISE_KB:g} kB):")
    for svc, pts in sorted(rss.items()):
        pids = sorted({p[2] for p in pts})
        late = [p for p in pts if p[0] >= a.warmup_min]
        if len(pids) > 1:
            lines.append(f"  {svc}: restarted ({len(pids)} pids): not judged")
            continue
        if len(late) < 10:
            lines.append(f"  {svc}: too few samples after the warm-up ({len(late)})")
            ok = False
            continue
        s = slope([p[0] for p in late], [p[1] for p in late])
        rise = late[-1][1] - late[0][1]
        good = s < RSS_SLOPE_KB_PER_MIN and rise < RSS_RISE_KB
        ok &= good
        lines.append(f"  {svc}: RSS {late[0][1] / 1024:.1f} -> {late[-1][1] / 1024:.1f} MB "
                     f"(peak {max(p[1] for p in pts) / 1024:.1f}), slope {s:+.1f} kB/min, rise "
                     f"{rise:+.0f} kB: {'ok' if good else 'GROWS'}")
    lines.append(f"deadline misses per minute (criterion: last half <= {MISS_FACTOR:g} x first "
                 f"half + {MISS_ALLOWANCE:g}):")
    rates = {}
    for svc, pts in sorted(misses.items()):
        pts.sort()
        minutes = int(end_min) + 1
        per = []
        last = 0.0
        for m in range(minutes):
            inside = [c for t, c in pts if m <= t < m + 1]
            if not inside:
                per.append(None)
                continue
            per.append(max(inside) - last)
            last = max(inside)
        rates[svc] = per
        # whole minutes after the warm-up (the last, partial minute would lower the second half)
        judged = [(m, r) for m, r in enumerate(per)
                  if r is not None and m >= a.warmup_min and m + 1 <= end_min]
        if len(judged) < 2:
            lines.append(f"  {svc}: too few minutes: {per}")
            continue
        half = len(judged) // 2
        first = sum(r for _, r in judged[:half]) / half
        second = sum(r for _, r in judged[half:]) / (len(judged) - half)
        good = second <= MISS_FACTOR * first + MISS_ALLOWANCE
        ok &= good
        lines.append(f"  {svc}: per minute {[None if r is None else int(r) for r in per]}; "
                     f"mean {first:.0f} then {second:.0f}: {'ok' if good else 'GROWS'}; health "
                     f"modes seen {modes.get(svc)}")
    lines.append("verdict: " + ("pass" if ok else "FAIL"))
    text = "\n".join(lines)
    print(text)
    open(os.path.join(d, "verdict.txt"), "w").write(text + "\n")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(10, 8), sharex=True)
    for svc, pts in sorted(rss.items()):
        ax1.plot([p[0] for p in pts], [p[1] / 1024 for p in pts], label=svc)
    ax1.axvline(a.warmup_min, color="grey", ls=":", label="end of warm-up")
    ax1.set_ylabel("resident memory VmRSS (MB)")
    ax1.set_title("soak: resident memory per process (sampled every second)")
    ax1.legend(loc="center right")
    ax1.grid(alpha=0.3)
    for svc, per in sorted(rates.items()):
        xs = [m + 0.5 for m, r in enumerate(per) if r is not None]
        ax2.plot(xs, [r for r in per if r is not None], marker="o", label=f"{svc} misses/min")
    ax2.set_ylabel("deadline misses per minute")
    ax2.set_xlabel("time (min)")
    ax2.grid(alpha=0.3)
    ax3 = ax2.twinx()
    ax3.plot([p[0] for p in load], [p[1] for p in load], color="black", alpha=0.3, lw=0.8,
             label="load average (1 min)")
    ax3.set_ylabel("load average")
    h1, l1 = ax2.get_legend_handles_labels()
    h3, l3 = ax3.get_legend_handles_labels()
    ax2.legend(h1 + h3, l1 + l3, loc="upper left", fontsize=8)
    ax2.set_title("deadline misses per minute per service (ServiceHealth.deadline_missed)")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "soak.png"), dpi=100)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
