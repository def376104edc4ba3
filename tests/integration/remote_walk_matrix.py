#!/usr/bin/env python3
"""The walk with the MPC on another emulated host, for every vendor pair, in lockstep and realtime
(issue #14 §1), open and with DDS Security (issue #17): a measurement command, not a CI test.

    sudo tests/integration/remote_walk_matrix.py --bin build/bin [--domain 147] [--seconds 8]
        [--modes lockstep,realtime] [--pairs fast/fast,fast/cyclone,cyclone/fast,cyclone/cyclone]
        [--security off|on|both] [--repeat N] [--out DIR]

Each run is `deploy/launch.sh --services plant,mpc,wbc --place plant=a,wbc=a,mpc=b` with
deploy/scenarios/walk_forward.yaml (0.4 m/s) cut to --seconds; a pair A/B puts the plant and the
controller on vendor A (host a) and the MPC on vendor B (host b). With security on the launcher's
`--secure` makes a test CA for the run, its identities issued for the pair's handshake order
(docs/security.md). Prints one markdown row per run (and writes DIR/matrix.md, DIR/runs.json):
whether it fell, the mean forward speed, the plant's real-time factor (sim time / wall time of its
loop), the wall seconds per sim second, the CPU seconds of the whole launch per sim second
(launcher, services, and with --secure the making of the identities), the plans, the controller's
lockstep waits for a plan, the deadline misses, and for lockstep a hash of the plant's CSV log (equal
hashes: byte-identical runs). The load average is printed before and after.
"""
import argparse
import hashlib
import json
import os
import pathlib
import resource
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]


def uptime():
    with open("/proc/loadavg") as f:
        return " ".join(f.read().split()[:3])


def stopped_count(log, service, what):
    """The number before `what` in the last `stride-SERVICE: stopped:` line, or None."""
    lines = [l for l in log.splitlines() if l.startswith(f"stride-{service}: stopped:")]
    if not lines:
        return None
    words = [w.rstrip(",") for w in lines[-1].split(" ")]
    target = what.split(" ")
    for i in range(1, len(words)):
        if words[i:i + len(target)] == target:
            try:
                return int(words[i - 1])
            except ValueError:
                return None
    return None


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run_one(args, out, a, b, mode, secure, n):
    tag = f"{a}-{b}-{mode}-{'secure' if secure else 'open'}-{n}"
    folder = out / tag
    cmd = [str(ROOT / "deploy/launch.sh"), "--bin", str(args.bin), "--services", "plant,mpc,wbc",
           "--place", "plant=a,wbc=a,mpc=b", "--dds", f"plant={a},wbc={a},mpc={b}",
           "--domain", str(args.domain), "--logs", str(folder / "logs"),
           "--scenario", str(ROOT / "deploy/scenarios/walk_forward.yaml"),
           "--arg", f"plant=--log-dir={folder / 'run'}", "--arg", f"plant=--duration={args.seconds}",
           "--arg", f"plant=--mode={mode}", "--grace", "3"]
    if secure:
        cmd.append("--secure")
    cpu0, t0 = children_cpu(), time.monotonic()
    with open(folder.with_suffix(".out"), "w") as log:
        status = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT)
    wall, cpu = time.monotonic() - t0, children_cpu() - cpu0
    row = {"pair": f"{a}/{b}", "mode": mode, "security": "on" if secure else "off", "exit": status,
           "launch_wall_s": round(wall, 2), "launch_cpu_s": round(cpu, 2)}
    summary_path = folder / "run" / "walk_forward_summary.json"
    if summary_path.exists():
        s = json.loads(summary_path.read_text())
        sim = s["sim_time_s"]
        misses = sum(s.get("deadline_misses", {}).values())
        row.update({
            "sim_s": round(sim, 3), "fell": s["fell"], "fall_time_s": s.get("fall_time_s"),
            "vx": round(s["velocity"]["achieved_vx_vy_yaw_rate"][0], 4),
            "rtf": round(s["real_time_factor"], 3),
            "wall_per_sim_s": round(s["wall_time_s"] / sim, 3) if sim > 0 else None,
            "cpu_per_sim_s": round(cpu / sim, 3) if sim > 0 else None,
            "plans": s["plans"]["count"], "deadline_misses": misses,
            "steps": s["gait"]["steps"],
            "csv_md5": hashlib.md5(pathlib.Path(s["csv"]).read_bytes()).hexdigest()[:10]
                       if mode == "lockstep" else "",
        })
    wbc_log = (folder / "logs" / "wbc.log")
    if wbc_log.exists():
        row["plan_waits"] = stopped_count(wbc_log.read_text(errors="replace"), "wbc",
                                          "lockstep plan waits")
    return row


COLUMNS = [("pair a/b", "pair"), ("mode", "mode"), ("security", "security"), ("exit", "exit"),
           ("fell", "fell"), ("v_x m/s", "vx"), ("real-time factor", "rtf"),
           ("wall s / sim s", "wall_per_sim_s"), ("CPU s / sim s", "cpu_per_sim_s"),
           ("plans", "plans"), ("wbc plan waits", "plan_waits"),
           ("deadline misses", "deadline_misses"), ("CSV md5", "csv_md5")]


def markdown_row(row):
    return "| " + " | ".join("" if row.get(k) is None else str(row.get(k)) for _, k in COLUMNS) + " |"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--bin", default=str(ROOT / "build/bin"))
    p.add_argument("--domain", type=int, default=147)
    p.add_argument("--seconds", type=float, default=8.0)
    p.add_argument("--modes", default="lockstep,realtime")
    p.add_argument("--pairs", default="fast/fast,fast/cyclone,cyclone/fast,cyclone/cyclone")
    p.add_argument("--security", choices=["off", "on", "both"], default="off")
    p.add_argument("--repeat", type=int, default=1)
    p.add_argument("--out", default=None)
    args = p.parse_args()
    out = pathlib.Path(args.out or tempfile.mkdtemp(prefix="stride-remote-matrix-"))
    out.mkdir(parents=True, exist_ok=True)
    pairs = [tuple(x.split("/")) for x in args.pairs.split(",")]
    modes = args.modes.split(",")
    security = {"off": [False], "on": [True], "both": [False, True]}[args.security]
    print(f"load average before: {uptime()}; output in {out}", flush=True)
    header = "| " + " | ".join(h for h, _ in COLUMNS) + " |"
    print(header)
    print("|" + "---|" * len(COLUMNS), flush=True)
    rows, lines = [], [header, "|" + "---|" * len(COLUMNS)]
    for n in range(args.repeat):
        for mode in modes:
            for a, b in pairs:
                for secure in security:  # open and secure back to back: the same load
                    row = run_one(args, out, a, b, mode, secure, n)
                    rows.append(row)
                    lines.append(markdown_row(row))
                    print(lines[-1], flush=True)
    print(f"load average after: {uptime()}")
    (out / "matrix.md").write_text("\n".join(lines) + "\n")
    (out / "runs.json").write_text(json.dumps(rows, indent=1) + "\n")
    return 0 if all(r["exit"] == 0 and r.get("fell") is False for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
