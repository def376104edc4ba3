#!/usr/bin/python3
"""stride-campaign: the disturbance campaign of the paper's Sec. IV-C (issue #13).

Runs scenarios over controllers in lockstep and writes one results table. A run is either the
services as separate processes over DDS, started by deploy/launch.sh (--runner launch), or the same
nodes in one process, stride-sim (--runner sim, the default: no discovery, no handshake latency,
about twice the real-time factor); both run the plant, the whole-body controller and the planner
in the same lockstep order. Every run is a persistent wrench at the robot, F_x along x and tau_y about y (the
plant decides where it acts: see docs/plant.md), from --push-start for --push-duration while
stepping in place (standing for "tsc"); the run ends at --end and survives when the torso height
never drops below --fall-height.

  stride-campaign run     --controller tsc --fx -50 --tau 20 --out DIR     one run
  stride-campaign push    --controllers tsc --out DIR                     the paper's push, full logs
  stride-campaign grid    --controllers tsc --fx -150:150:10 --tau -50:50:5 --out DIR
  stride-campaign region  --controllers tsc --rays 16 --resolution 0.02 --out DIR
  stride-campaign jobs    region|grid [the same options]    one command per task, for GNU parallel
  stride-campaign collect region|grid [the same options]    the table and summary from finished runs
  stride-campaign figures --out DIR                                       Figs. 2, 4 and 5 as PNG

Runs go to DIR/runs/<controller>/fx<F>_tau<T>/ with their result.json (written last, atomically):
a run whose result.json exists is not run again, so an interrupted campaign resumes where it
stopped. Runs execute in parallel (--jobs, default 2), each in its own network namespace when that
can be made (root; else on distinct DDS domains of the campaign range 210-214). Progress lines
give the runs done, the time per run and an estimate of the time left. See docs/experiments.md.
"""

import argparse
import concurrent.futures
import csv
import json
import math
import os
import queue
import shutil
import signal
import subprocess
import sys
import threading
import time

SOURCE_DIR = os.environ.get("STRIDE_SOURCE_DIR", "@STRIDE_SOURCE_DIR@")
BIN_DIR = os.environ.get("STRIDE_BIN_DIR", "@STRIDE_BIN_DIR@")
if SOURCE_DIR.startswith("@"):  # run from the source tree, not the configured copy
    SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    BIN_DIR = os.path.join(SOURCE_DIR, "build", "bin")

CAMPAIGN_DOMAINS = (210, 214)  # stride/bus/test_domains.hpp: kCampaign

# Each controller is the set of services launch.sh starts, or stride-sim's --planner. The planners
# step in place (gait: step, the paper's push protocol); the TSC alone stands.
CONTROLLERS = {
    "tsc": {"services": ["plant", "wbc"], "planner": "none", "gait": "auto",
            "label": "TSC alone (no planner)", "color": "tab:gray"},
    "mpc": {"services": ["plant", "wbc", "mpc"], "planner": "mpc", "gait": "step",
            "label": "MPC (proposed)", "color": "tab:red"},
    "wmg": {"services": ["plant", "wbc", "wmg"], "planner": "wmg", "gait": "step",
            "label": "WMG (Herdt 2010)", "color": "tab:green"},
    "hlip": {"services": ["plant", "wbc", "hlip"], "planner": "hlip", "gait": "step",
             "label": "H-LIP (Xiong & Ames 2022)", "color": "tab:blue"},
}

PAPER_PUSH = (-50.0, 20.0)  # F_x (N), tau_y (N m): Figs. 2 and 4, the cross of Fig. 5


class CampaignError(Exception):
    pass


class Interrupted(Exception):
    pass


# SIGINT/SIGTERM: no new run starts, the running ones are stopped (SIGTERM to the launch.sh they
# run, which stops its services by pid) and leave no result, so that the same command resumes.
STOP = threading.Event()
PROCS = set()


def on_signal(signum, frame):
    STOP.set()
    for p in list(PROCS):
        try:
            p.terminate()
        except OSError:
            pass


def log(msg):
    print(msg, file=sys.stderr, flush=True)


def fmt_time(s):
    s = max(0, int(round(s)))
    return f"{s // 3600}h{s % 3600 // 60:02d}m{s % 60:02d}s" if s >= 3600 else f"{s // 60}m{s % 60:02d}s"


# ---- one run -------------------------------------------------------------------------------

def run_key(fx, tau):
    return f"fx{fx:+09.3f}_tau{tau:+09.3f}"


def scenario_text(args, controller, fx, tau, stop_on_fall, log_decimation):
    return f"""# written by stride-campaign
name: run
duration: {args.end}
mode: lockstep
terrain: {{type: flat}}
disturbances:
  - {{start: {args.push_start}, duration: {args.push_duration}, force: [{fx!r}, 0.0, 0.0], torque: [0.0, {tau!r}, 0.0]}}
velocity_commands:
  - {{time: 0.0, vx: 0.0, vy: 0.0, yaw_rate: 0.0, gait: {CONTROLLERS[controller]["gait"]}}}
failure: {{torso_height_below: {args.fall_height}, stop_on_fall: {str(stop_on_fall).lower()}}}
height_scan: {{enabled: false}}
lockstep: {{timeout_s: 20.0, command_source: wbc}}
log: {{enabled: true, folder: logs/run, decimation: {log_decimation}}}
"""


class Isolation:
    """Each run in its own network namespace (unshare -n), so parallel runs never meet on DDS."""

    def __init__(self, mode):
        self.enabled = False
        self.reason = ""
        if mode == "none":
            self.reason = "--isolate none"
            return
        probe = ["unshare", "--net", "--", "sh", "-c", "ip link set lo up"]
        try:
            ok = subprocess.run(probe, capture_output=True, timeout=10).returncode == 0
        except (OSError, subprocess.TimeoutExpired):
            ok = False
        if ok:
            self.enabled = True
        elif mode == "netns":
            raise CampaignError("--isolate netns: cannot make a network namespace (unshare -n needs root)")
        else:
            self.reason = "cannot make a network namespace (not root?): runs use distinct DDS domains"

    def wrap(self, cmd):
        if not self.enabled:
            return cmd
        return ["unshare", "--net", "--fork", "--kill-child=SIGTERM", "--", "sh", "-c",
                'ip link set lo up && exec "$@"', "sh"] + cmd


def run_dir(out, controller, fx, tau):
    return os.path.join(out, "runs", controller, run_key(fx, tau))


def read_result(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def execute_run(args, controller, fx, tau, domain, isolation, full_log=False):
    """Runs one scenario (or returns the stored result); returns the result dict."""
    folder = run_dir(args.out, controller, fx, tau)
    result_path = os.path.join(folder, "result.json")
    done = read_result(result_path)
    if done is not None and done.get("status") == "ok" and (not full_log or done.get("full_log")):
        done["cached"] = True
        return done
    spec = CONTROLLERS[controller]
    if os.path.isdir(folder):
        shutil.rmtree(folder)
    os.makedirs(folder)
    scenario = os.path.join(folder, "scenario.yaml")
    with open(scenario, "w") as f:
        f.write(scenario_text(args, controller, fx, tau, stop_on_fall=not full_log,
                              log_decimation=args.log_decimation))
    wall_limit = max(60.0, 20.0 * args.end)
    if args.runner == "sim":
        cmd = [os.path.join(BIN_DIR, "stride-sim"), "--scenario", scenario,
               "--planner", spec["planner"], "--log-dir", os.path.join(folder, "run"),
               "--duration", str(args.end), "--quiet"]
    else:
        cmd = [os.path.join(SOURCE_DIR, "deploy", "launch.sh"),
               "--services", ",".join(spec["services"]), "--dds", args.dds, "--domain", str(domain),
               "--bin", BIN_DIR, "--logs", os.path.join(folder, "logs"), "--scenario", scenario,
               "--arg", f"plant=--duration={args.end}",
               "--arg", "plant=--log-dir=" + os.path.join(folder, "run"),
               "--duration", str(wall_limit)]
    if STOP.is_set():
        raise Interrupted()
    t0 = time.monotonic()
    with open(os.path.join(folder, "launch.out"), "w") as out:
        wrapped = isolation.wrap(cmd) if args.runner == "launch" else cmd
        proc = subprocess.Popen(wrapped, stdout=out, stderr=subprocess.STDOUT)
        PROCS.add(proc)
        if STOP.is_set():
            proc.terminate()
        proc.wait()
        PROCS.discard(proc)
    wall = time.monotonic() - t0
    # A Ctrl-C reaches the whole process group: the child may die of it before our handler has
    # set STOP, so a child ended by SIGINT/SIGTERM is an interruption too, never an error result.
    stopped_by_signal = proc.returncode in (-signal.SIGINT, -signal.SIGTERM,
                                            128 + signal.SIGINT, 128 + signal.SIGTERM)
    if STOP.is_set() or stopped_by_signal:
        STOP.set()
        shutil.rmtree(folder, ignore_errors=True)
        raise Interrupted()
    result = {"controller": controller, "fx": fx, "tau": tau, "wall_s": round(wall, 3),
              "runner": args.runner,
              "exit_status": proc.returncode, "full_log": full_log,
              "push_start": args.push_start, "push_duration": args.push_duration, "end": args.end,
              "fall_height": args.fall_height}
    summary = read_result(os.path.join(folder, "run", "run_summary.json"))
    if summary is None or proc.returncode != 0:
        result.update(status="error", survived=None,
                      message=f"launch.sh exit {proc.returncode}; see {folder}/launch.out")
    else:
        fell = bool(summary["fell"])
        reached_end = summary.get("end_reason") == "duration" and \
            summary.get("sim_time_s", 0.0) >= args.end - 1e-6
        result.update(status="ok" if (fell or reached_end) else "error",
                      survived=(not fell) and reached_end, fell=fell,
                      fall_time_s=summary.get("fall_time_s"),
                      min_torso_height_m=summary.get("min_torso_height_m"),
                      max_abs_pitch_rad=summary.get("max_abs_pitch_rad"),
                      sim_time_s=summary.get("sim_time_s"),
                      real_time_factor=summary.get("real_time_factor"),
                      end_reason=summary.get("end_reason"),
                      csv=os.path.join(folder, "run", "run.csv"))
        if result["status"] == "error":
            result["message"] = f"ended early ({summary.get('end_reason')}) without a fall"
        if not full_log and not args.keep_logs:
            try:
                os.remove(os.path.join(folder, "run", "run.csv"))
                result["csv"] = None
            except OSError:
                pass
    tmp = result_path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(result, f, indent=1)
    os.replace(tmp, result_path)
    result["cached"] = False
    return result


class Runner:
    """Runs scenarios on a pool of --jobs workers with progress and an estimate of the time left."""

    def __init__(self, args, total_estimate):
        self.args = args
        self.isolation = Isolation(args.isolate)
        if self.isolation.reason and args.isolate != "none":
            log(f"stride-campaign: {self.isolation.reason}")
        self.domains = queue.Queue()
        first, last = args.domain, args.domain + (0 if self.isolation.enabled else args.jobs - 1)
        if not self.isolation.enabled and not (CAMPAIGN_DOMAINS[0] <= first and last <= CAMPAIGN_DOMAINS[1]):
            log(f"stride-campaign: note: domains {first}-{last} leave the campaign range "
                f"{CAMPAIGN_DOMAINS[0]}-{CAMPAIGN_DOMAINS[1]}")
        for d in range(first, last + 1):
            for _ in range(args.jobs if self.isolation.enabled else 1):
                self.domains.put(d)
        self.lock = threading.Lock()
        self.total = total_estimate
        self.done = 0
        self.fresh_wall = []
        self.start = time.monotonic()
        self.errors = []

    def run(self, controller, fx, tau, full_log=False):
        domain = self.domains.get()
        try:
            r = execute_run(self.args, controller, fx, tau, domain, self.isolation, full_log)
            if r.get("status") == "error" and not r.get("cached") and not STOP.is_set():
                log(f"stride-campaign: {controller} ({fx:+.1f}, {tau:+.1f}): {r.get('message')}; retrying once")
                shutil.rmtree(run_dir(self.args.out, controller, fx, tau), ignore_errors=True)
                r = execute_run(self.args, controller, fx, tau, domain, self.isolation, full_log)
        finally:
            self.domains.put(domain)
        self.report(r)
        return r

    def report(self, r):
        with self.lock:
            self.done += 1
            if not r.get("cached"):
                self.fresh_wall.append(r["wall_s"])
            if r.get("status") == "error":
                self.errors.append(r)
            self.total = max(self.total, self.done)
            left = self.total - self.done
            per = sum(self.fresh_wall) / len(self.fresh_wall) if self.fresh_wall else None
            eta = f"~{fmt_time(left * per / self.args.jobs)} left" if per else "time left: unknown"
            if r.get("status") == "error":
                what = "ERROR " + r.get("message", "")
            elif r["survived"]:
                what = f"survived (min torso {r['min_torso_height_m']:.3f} m)"
            else:
                what = f"fell at {r['fall_time_s']:.2f} s"
            src = "stored" if r.get("cached") else f"{r['wall_s']:.1f} s wall, RTF {r.get('real_time_factor') or 0:.2f}"
            log(f"[{self.done:4d}/{self.total:4d}] {r['controller']:4s} Fx {r['fx']:+7.1f} N  "
                f"tau_y {r['tau']:+6.1f} N m: {what} ({src}); elapsed "
                f"{fmt_time(time.monotonic() - self.start)}, {eta}")

    def map(self, fn, items):
        with concurrent.futures.ThreadPoolExecutor(max_workers=self.args.jobs) as pool:
            results = list(pool.map(fn, items))
        if STOP.is_set():
            raise Interrupted()
        return results


# ---- region search ----------------------------------------------------------------------------

def ray_angles(n):
    return [2.0 * math.pi * k / n for k in range(n)]


def ray_point(args, theta, r):
    # rays in the plane scaled by the box (F_max, tau_max); exact zeros on the axes
    fx = r * args.fx_max * math.cos(theta)
    tau = r * args.tau_max * math.sin(theta)
    return (round(fx, 6) + 0.0, round(tau, 6) + 0.0)


def bisect_ray(args, run, controller, theta):
    """Largest surviving radius along the ray (normalized to the box), by bisection."""
    lo, hi = 0.0, 1.0
    runs = []
    r = run(controller, *ray_point(args, theta, hi))
    runs.append(r)
    if r.get("status") == "error":
        return {"theta": theta, "lo": None, "hi": None, "error": r.get("message"), "runs": len(runs)}
    if r["survived"]:
        lo = hi
    while hi - lo > args.resolution:
        mid = 0.5 * (lo + hi)
        r = run(controller, *ray_point(args, theta, mid))
        runs.append(r)
        if r.get("status") == "error":
            return {"theta": theta, "lo": lo, "hi": hi, "error": r.get("message"), "runs": len(runs)}
        if r["survived"]:
            lo = mid
        else:
            hi = mid
    capped = lo >= 1.0
    b = 1.0 if capped else 0.5 * (lo + hi)  # the boundary: midpoint of the last bracket
    fx, tau = ray_point(args, theta, b)
    return {"theta": theta, "lo": lo, "hi": hi, "boundary": b, "capped": capped,
            "fx": fx, "tau": tau, "runs": len(runs)}


def region_summary(args, controller, rays, origin, cross):
    pts = [(r["fx"], r["tau"]) for r in rays if "fx" in r]
    area = 0.0
    if len(pts) == len(rays) and len(pts) >= 3:
        for (x0, y0), (x1, y1) in zip(pts, pts[1:] + pts[:1]):
            area += x0 * y1 - x1 * y0
        area = 0.5 * abs(area)
    def intercept(theta):
        for r in rays:
            if abs(math.remainder(r["theta"] - theta, 2 * math.pi)) < 1e-9 and "fx" in r:
                half = 0.5 * (r["hi"] - r["lo"]) * args.fx_max
                return {"fx": r["fx"], "plus_minus": half, "capped": r["capped"]}
        return None
    return {"controller": controller, "label": CONTROLLERS[controller]["label"],
            "origin_survived": origin.get("survived"),
            "area_N_Nm": area if origin.get("survived") else 0.0,
            "fx_intercept_positive": intercept(0.0), "fx_intercept_negative": intercept(math.pi),
            "paper_push": {"fx": PAPER_PUSH[0], "tau": PAPER_PUSH[1], "survived": cross.get("survived"),
                           "fall_time_s": cross.get("fall_time_s"),
                           "min_torso_height_m": cross.get("min_torso_height_m")},
            "rays": rays, "resolution": args.resolution, "fx_max": args.fx_max,
            "tau_max": args.tau_max, "runs": sum(r["runs"] for r in rays) + 2,
            "complete": all("fx" in r for r in rays) and origin.get("status") == "ok"}


def print_claims(summaries):
    by = {s["controller"]: s for s in summaries}
    lines = []
    for s in summaries:
        pp = s["paper_push"]
        neg, pos = s["fx_intercept_negative"], s["fx_intercept_positive"]
        lines.append(f"{s['controller']:5s} area {s['area_N_Nm']:8.1f} N·N m; F_x intercepts "
                     f"{neg['fx'] if neg else float('nan'):+7.1f} / {pos['fx'] if pos else float('nan'):+7.1f} N; "
                     f"(-50, 20): {'survived' if pp['survived'] else 'fell'}")
    if "tsc" in by:
        ok = by["tsc"]["paper_push"]["survived"] is False
        lines.append(f"{'PASS' if ok else 'FAIL'}: the TSC alone falls under (-50 N, 20 N m)")
    if "mpc" in by:
        m = by["mpc"]
        lines.append(f"{'PASS' if m['paper_push']['survived'] else 'FAIL'}: the MPC survives (-50 N, 20 N m)")
        for b in ("wmg", "hlip"):
            if b not in by:
                continue
            s = by[b]
            lines.append(f"{'PASS' if s['paper_push']['survived'] is False else 'FAIL'}: {b} falls under (-50 N, 20 N m)")
            lines.append(f"{'PASS' if m['area_N_Nm'] > s['area_N_Nm'] else 'FAIL'}: MPC area "
                         f"{m['area_N_Nm']:.1f} > {b} area {s['area_N_Nm']:.1f}")
            for side in ("negative", "positive"):
                a, c = s[f"fx_intercept_{side}"], m[f"fx_intercept_{side}"]
                if a and c:
                    ok = abs(a["fx"]) >= abs(c["fx"]) - max(a["plus_minus"], c["plus_minus"])
                    lines.append(f"{'PASS' if ok else 'FAIL'}: along tau_y = 0 ({side} F_x) {b} reaches "
                                 f"{a['fx']:+.1f} N, the MPC {c['fx']:+.1f} N")
    return lines


# ---- commands -------------------------------------------------------------------------------

def parse_range(text, name):
    try:
        parts = [float(p) for p in text.split(":")]
    except ValueError:
        raise CampaignError(f"{name} = '{text}': expected START:STOP:STEP or a number")
    if len(parts) == 1:
        return parts
    if len(parts) != 3 or parts[2] <= 0 or parts[1] < parts[0]:
        raise CampaignError(f"{name} = '{text}': expected START:STOP:STEP with STOP >= START, STEP > 0")
    n = int(math.floor((parts[1] - parts[0]) / parts[2] + 1e-9)) + 1
    return [round(parts[0] + i * parts[2], 6) + 0.0 for i in range(n)]


def controllers_of(args):
    names = [c for c in args.controllers.split(",") if c]
    for c in names:
        if c not in CONTROLLERS:
            raise CampaignError(f"--controllers: unknown controller '{c}' (known: {', '.join(CONTROLLERS)})")
    if not names:
        raise CampaignError("--controllers: none given")
    return names


def write_table(out):
    rows = []
    root = os.path.join(out, "runs")
    for controller in sorted(os.listdir(root)) if os.path.isdir(root) else []:
        for key in sorted(os.listdir(os.path.join(root, controller))):
            r = read_result(os.path.join(root, controller, key, "result.json"))
            if r:
                rows.append(r)
    fields = ["controller", "fx", "tau", "status", "survived", "fall_time_s", "min_torso_height_m",
              "max_abs_pitch_rad", "sim_time_s", "wall_s", "real_time_factor", "end_reason",
              "push_start", "push_duration", "end", "fall_height"]
    path = os.path.join(out, "results.csv")
    with open(path + ".tmp", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(r)
    os.replace(path + ".tmp", path)
    return path, rows


def save_json(path, data):
    with open(path + ".tmp", "w") as f:
        json.dump(data, f, indent=1)
    os.replace(path + ".tmp", path)


def cmd_run(args):
    controllers_of(argparse.Namespace(controllers=args.controller))
    runner = Runner(args, 1)
    r = runner.run(args.controller, args.fx, args.tau, full_log=args.full_log)
    write_table(args.out)
    print(json.dumps(r, indent=1))
    return 0 if r.get("status") == "ok" else 1


def cmd_push(args):
    names = controllers_of(args)
    runner = Runner(args, len(names))
    results = runner.map(lambda c: runner.run(c, *PAPER_PUSH, full_log=True), names)
    write_table(args.out)
    save_json(os.path.join(args.out, "push_paper.json"), results)
    for r in results:
        print(f"{r['controller']}: {'survived' if r.get('survived') else 'fell'} under (-50 N, 20 N m)"
              f"; min torso height {r.get('min_torso_height_m')}, max |pitch| "
              f"{r.get('max_abs_pitch_rad')} rad")
    for line in push_claims(results):
        print(line)
    return 0 if not runner.errors else 1


def push_claims(results):
    """The paper's cheap claims at (-50 N, 20 N m): the MPC survives, the baselines and the TSC
    alone fall."""
    lines = []
    for r in results:
        if r.get("status") != "ok":
            continue
        c = r["controller"]
        want_survive = c == "mpc"
        ok = bool(r["survived"]) == want_survive
        what = "survives" if want_survive else "falls"
        got = "survived" if r["survived"] else f"fell at {r['fall_time_s']:.2f} s"
        lines.append(f"{'PASS' if ok else 'FAIL'}: {c} {what} under (-50 N, 20 N m) ({got})")
    return lines


def grid_points(args):
    return [(c, fx, tau) for c in controllers_of(args)
            for fx in parse_range(args.fx, "--fx") for tau in parse_range(args.tau, "--tau")]


def cmd_grid(args):
    pts = grid_points(args)
    runner = Runner(args, len(pts))
    runner.map(lambda p: runner.run(*p), pts)
    path, rows = write_table(args.out)
    print(f"stride-campaign: {len(rows)} runs in {path}")
    return 0 if not runner.errors else 1


def region_tasks(args):
    return [(c, theta) for c in controllers_of(args) for theta in ray_angles(args.rays)]


def collect_region(args, run):
    names = controllers_of(args)
    summaries = []
    for c in names:
        origin = run(c, 0.0, 0.0)
        cross = run(c, *PAPER_PUSH)
        rays = [bisect_ray(args, run, c, theta) for theta in ray_angles(args.rays)] \
            if origin.get("survived") else []
        summaries.append(region_summary(args, c, rays, origin, cross))
    return summaries


def stored_lookup(args, missing):
    """A run() that only reads stored results (and lists the missing ones)."""
    def stored(controller, fx, tau, full_log=False):
        r = read_result(os.path.join(run_dir(args.out, controller, fx, tau), "result.json"))
        if r is None:
            missing.append((controller, fx, tau))
            return {"status": "error", "message": "not run", "survived": None}
        return r
    return stored


def cmd_region(args):
    names = controllers_of(args)
    est = len(names) * (2 + args.rays * (1 + math.ceil(math.log2(1.0 / args.resolution))))
    runner = Runner(args, est)
    t0 = time.monotonic()
    # origin and cross first, then the rays in parallel (each ray's bisection is sequential)
    first = runner.map(lambda p: runner.run(*p),
                       [(c, 0.0, 0.0) for c in names] + [(c, *PAPER_PUSH) for c in names])
    standing = {c for c, r in zip(names, first) if r.get("survived")}
    for c in names:
        if c not in standing:
            log(f"stride-campaign: {c} does not survive without a push: its region is empty")
    runner.total -= sum(args.rays * (1 + math.ceil(math.log2(1.0 / args.resolution)))
                        for c in names if c not in standing)
    runner.map(lambda t: bisect_ray(args, runner.run, *t),
               [t for t in region_tasks(args) if t[0] in standing])
    missing = []
    summaries = collect_region(args, stored_lookup(args, missing))  # all stored by now
    if missing:
        raise CampaignError(f"{len(missing)} runs of the region have no result, e.g. {missing[0]}")
    return finish_region(args, summaries, time.monotonic() - t0, runner)


def finish_region(args, summaries, wall, runner=None):
    path, rows = write_table(args.out)
    fresh = [r for r in rows if r.get("wall_s")]
    data = {"summaries": summaries, "wall_s": wall, "runs": len(rows),
            "mean_run_wall_s": sum(r["wall_s"] for r in fresh) / len(fresh) if fresh else None,
            "mean_rtf": (sum(r.get("real_time_factor") or 0 for r in fresh) / len(fresh)) if fresh else None}
    save_json(os.path.join(args.out, "region_summary.json"), data)
    for line in print_claims(summaries):
        print(line)
    print(f"stride-campaign: {len(rows)} runs, table {path}, summary {args.out}/region_summary.json")
    incomplete = [s["controller"] for s in summaries if not s["complete"]]
    if incomplete:
        print(f"stride-campaign: incomplete regions: {', '.join(incomplete)}")
        return 1
    return 0 if runner is None or not runner.errors else 1


def cmd_jobs(args):
    """One shell command per task, for GNU parallel or a Slurm job array."""
    exe = os.path.abspath(sys.argv[0])
    common = [f"--out={args.out}", f"--push-start={args.push_start}", f"--push-duration={args.push_duration}",
              f"--end={args.end}", f"--fall-height={args.fall_height}", f"--dds={args.dds}",
              f"--domain={args.domain}", "--jobs=1", f"--isolate={args.isolate}",
              f"--log-decimation={args.log_decimation}", f"--runner={args.runner}"]
    if args.keep_logs:
        common.append("--keep-logs")
    lines = []
    if args.mode == "grid":
        for c, fx, tau in grid_points(args):
            lines.append([exe, "run", f"--controller={c}", f"--fx={fx}", f"--tau={tau}"] + common)
    else:
        box = [f"--rays={args.rays}", f"--resolution={args.resolution}", f"--fx-max={args.fx_max}",
               f"--tau-max={args.tau_max}"]
        for c in controllers_of(args):
            lines.append([exe, "run", f"--controller={c}", "--fx=0", "--tau=0"] + common)
            lines.append([exe, "run", f"--controller={c}", f"--fx={PAPER_PUSH[0]}", f"--tau={PAPER_PUSH[1]}"] + common)
            for k in range(args.rays):
                lines.append([exe, "ray", f"--controller={c}", f"--ray={k}"] + box + common)
    for argv in lines:
        print(" ".join(argv))
    return 0


def cmd_ray(args):
    controllers_of(argparse.Namespace(controllers=args.controller))
    runner = Runner(args, 1 + math.ceil(math.log2(1.0 / args.resolution)))
    r = bisect_ray(args, runner.run, args.controller, ray_angles(args.rays)[args.ray])
    print(json.dumps(r))
    return 0 if "error" not in r else 1


def cmd_collect(args):
    if args.mode == "grid":
        missing = [p for p in grid_points(args)
                   if read_result(os.path.join(run_dir(args.out, *p), "result.json")) is None]
        path, rows = write_table(args.out)
        print(f"stride-campaign: {len(rows)} runs in {path}; {len(missing)} missing")
        return 0 if not missing else 1
    missing = []
    summaries = collect_region(args, stored_lookup(args, missing))
    if missing:
        print(f"stride-campaign: {len(missing)} runs missing, e.g. {missing[0]}")
    return finish_region(args, summaries, 0.0) if not missing else 1


def cmd_figures(args):
    here = os.path.dirname(os.path.abspath(__file__))
    script = os.path.join(here, "campaign_figures.py")
    if not os.path.exists(script):
        script = os.path.join(SOURCE_DIR, "experiments", "campaign", "campaign_figures.py")
    return subprocess.run(["/usr/bin/python3", script, args.out]).returncode


def main(argv=None):
    p = argparse.ArgumentParser(prog="stride-campaign", description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="command", required=True)

    def common(sp):
        sp.add_argument("--out", required=True, help="campaign folder (runs/, results.csv, summaries)")
        sp.add_argument("--push-start", type=float, default=1.0, help="s (default 1.0)")
        sp.add_argument("--push-duration", type=float, default=2.5, help="s (default 2.5)")
        sp.add_argument("--end", type=float, default=6.5, help="s of sim time (default 6.5)")
        sp.add_argument("--fall-height", type=float, default=0.3, help="m: torso height of a fall (default 0.3)")
        sp.add_argument("--runner", choices=["sim", "launch"], default="sim",
                        help="stride-sim in one process (default) or the services over DDS (launch.sh)")
        sp.add_argument("--dds", default="cyclone", help="launch.sh --dds spec (default cyclone)")
        sp.add_argument("--domain", type=int, default=CAMPAIGN_DOMAINS[0], help="first DDS domain (default 210)")
        sp.add_argument("--jobs", type=int, default=2, help="runs at once (default 2)")
        sp.add_argument("--isolate", choices=["auto", "netns", "none"], default="auto",
                        help="each run in its own network namespace (default: when possible)")
        sp.add_argument("--log-decimation", type=int, default=10, help="plant CSV rows every N ticks")
        sp.add_argument("--keep-logs", action="store_true", help="keep every run's CSV log")

    def box(sp):
        sp.add_argument("--rays", type=int, default=16, help="rays from the origin (default 16)")
        sp.add_argument("--resolution", type=float, default=0.02,
                        help="bisection stops when the bracket is below this fraction of the box (default 0.02)")
        sp.add_argument("--fx-max", type=float, default=150.0, help="N: the box along F_x (default 150)")
        sp.add_argument("--tau-max", type=float, default=50.0, help="N m: the box along tau_y (default 50)")

    def grid(sp):
        sp.add_argument("--fx", default="-150:150:10", help="N, START:STOP:STEP (default -150:150:10)")
        sp.add_argument("--tau", default="-50:50:5", help="N m, START:STOP:STEP (default -50:50:5)")

    sp = sub.add_parser("run", help="one run")
    common(sp)
    sp.add_argument("--controller", required=True)
    sp.add_argument("--fx", type=float, required=True)
    sp.add_argument("--tau", type=float, required=True)
    sp.add_argument("--full-log", action="store_true", help="do not stop at the fall, keep the CSV")
    sp.set_defaults(fn=cmd_run)
    sp = sub.add_parser("push", help="the paper's push (-50 N, 20 N m) with full logs, for Figs. 2 and 4")
    common(sp)
    sp.add_argument("--controllers", default="tsc")
    sp.set_defaults(fn=cmd_push)
    sp = sub.add_parser("grid", help="a coarse grid of (F_x, tau_y)")
    common(sp)
    grid(sp)
    sp.add_argument("--controllers", default="tsc")
    sp.set_defaults(fn=cmd_grid)
    sp = sub.add_parser("region", help="the recoverable region along rays, by bisection")
    common(sp)
    box(sp)
    sp.add_argument("--controllers", default="tsc")
    sp.set_defaults(fn=cmd_region)
    sp = sub.add_parser("ray", help="one ray's bisection (a task of 'jobs region')")
    common(sp)
    box(sp)
    sp.add_argument("--controller", required=True)
    sp.add_argument("--ray", type=int, required=True, help="index k of the ray at 2 pi k / rays")
    sp.set_defaults(fn=cmd_ray)
    for name, fn in (("jobs", cmd_jobs), ("collect", cmd_collect)):
        sp = sub.add_parser(name, help="one command per task (for GNU parallel / Slurm)" if name == "jobs"
                            else "the table and summary from the finished runs")
        sp.add_argument("mode", choices=["region", "grid"])
        common(sp)
        box(sp)
        grid(sp)
        sp.add_argument("--controllers", default="tsc")
        sp.set_defaults(fn=fn)
    sp = sub.add_parser("figures", help="Figs. 2, 4 and 5 as PNG from a campaign folder")
    sp.add_argument("--out", required=True)
    sp.set_defaults(fn=cmd_figures)

    args = p.parse_args(argv)
    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    try:
        if hasattr(args, "jobs") and args.jobs < 1:
            raise CampaignError(f"--jobs = {args.jobs}: expected at least 1")
        if hasattr(args, "resolution") and not (0.0 < args.resolution < 1.0):
            raise CampaignError(f"--resolution = {args.resolution}: expected a fraction in (0, 1)")
        if hasattr(args, "rays") and args.rays < 4:
            raise CampaignError(f"--rays = {args.rays}: expected at least 4")
        if hasattr(args, "ray") and not (0 <= args.ray < args.rays):
            raise CampaignError(f"--ray = {args.ray}: expected 0..{args.rays - 1}")
        if hasattr(args, "end") and not (args.end > 0 and args.push_start >= 0 and args.push_duration >= 0):
            raise CampaignError("--end, --push-start, --push-duration: expected positive times")
        if hasattr(args, "fall_height") and not args.fall_height > 0:
            raise CampaignError(f"--fall-height = {args.fall_height}: expected > 0")
        if args.command != "figures":
            os.makedirs(args.out, exist_ok=True)
        return args.fn(args)
    except CampaignError as e:
        print(f"stride-campaign: {e}", file=sys.stderr)
        return 2
    except (KeyboardInterrupt, Interrupted):
        print("stride-campaign: interrupted; run the same command again to resume", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
