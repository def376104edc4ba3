#!/usr/bin/python3
"""stride-plot on the committed standing run, on the same run with the optional signal files
(planned footsteps, solver times, deadline-miss events), on a small SRB run in the MPC tests'
format, and on bad input. Checks the seven PNGs per run, what each says is missing, and the exit
status and message of bad input.

    /usr/bin/python3 tests/viewer/test_stride_plot.py SOURCE_DIR BUILD_DIR
"""
import json
import math
import os
import shutil
import subprocess
import sys

source, build = sys.argv[1], sys.argv[2]
tool = os.path.join(build, "bin", "stride-plot")
run = os.path.join(source, "tests", "data", "view_push_xy")
work = os.path.join(build, "stride_plot_test")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []
KINDS = ("velocity", "attitude", "footsteps", "forces", "disturbance", "solve_times", "deadline_misses")


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def plot(run_dir, out, *extra):
    p = subprocess.run([tool, run_dir, "--out", out, *extra], capture_output=True, text=True, timeout=100)
    return p.returncode, p.stdout, p.stderr


def is_png(path):
    with open(path, "rb") as f:
        head = f.read(24)
    # PNG signature, then the IHDR width and height
    w = int.from_bytes(head[16:20], "big")
    h = int.from_bytes(head[20:24], "big")
    return head[:8] == b"\x89PNG\r\n\x1a\n" and w >= 400 and h >= 300


def expect_set(out, name):
    with open(os.path.join(out, "index.json")) as f:
        index = json.load(f)
    for k in KINDS:
        path = os.path.join(out, f"{name}_{k}.png")
        check(os.path.exists(path) and is_png(path), f"{path} is a PNG of at least 400x300")
    return index


# 1. today's run: no planner, no solver times, no miss events; each plot says so
out = os.path.join(work, "plain")
rc, so, se = plot(run, out)
check(rc == 0, f"stride-plot on the committed run exits 0 (got {rc}: {se.strip()})")
index = expect_set(out, "push_xy")
check(any("no footsteps_planned.csv" in n for n in index["push_xy_footsteps.png"]),
      "the footsteps plot says there is no planner")
check(any("no solver_times.csv" in n for n in index["push_xy_solve_times.png"]),
      "the solve-time plot says there are no solver times")
check(index["push_xy_velocity.png"] == [], "the velocity plot has the scenario's command")
check(index["push_xy_forces.png"] == [], "the force plot has both feet")
check(index["push_xy_disturbance.png"] == [], "the disturbance plot has the pushes")

# 2. with the optional files a planner and the services would write
full = os.path.join(work, "full_run")
shutil.copytree(run, full)
with open(os.path.join(full, "footsteps_planned.csv"), "w") as f:
    f.write("time,foot,x,y,touchdown_time\n0.5,0,0.20,-0.09,0.9\n0.6,0,0.22,-0.10,0.9\n0.6,1,0.40,0.09,1.3\n")
with open(os.path.join(full, "solver_times.csv"), "w") as f:
    f.write("time,service,solve_us,deadline_us\n")
    for k in range(100):
        f.write(f"{k * 0.04:.3f},mpc,{800 + 300 * math.sin(k):.0f},20000\n")
        f.write(f"{k * 0.04:.3f},wbc,{40 + 1500 * (k == 50):.0f},1000\n")
with open(os.path.join(full, "deadline_misses.csv"), "w") as f:
    f.write("time,source\n2.0,wbc\n2.5,stride/joint_command\n")
out = os.path.join(work, "full")
rc, so, se = plot(full, out)
check(rc == 0, f"stride-plot with the optional files exits 0 (got {rc}: {se.strip()})")
index = expect_set(out, "push_xy")
check(index["push_xy_footsteps.png"] == [], "planned footsteps are plotted")
check(index["push_xy_solve_times.png"] == [], "solver times are plotted")
check(index["push_xy_deadline_misses.png"] == [], "deadline-miss events are plotted")

# 3. an SRB run in the MPC tests' format
srb = os.path.join(work, "srb_runs")
os.makedirs(srb)
with open(os.path.join(srb, "walk.csv"), "w") as f:
    f.write("t,px,py,pz,vx,vy,vz,roll,pitch,yaw,droll,dpitch,dyaw,cx,cy,cz,Fx,Fy,Fz,mx,my,mz,"
            "stance,cmd_vx,cmd_vy,cmd_wz,disturbed\n")
    for k in range(200):
        t = k * 0.01
        f.write(f"{t},{0.3 * t},{0.02 * math.sin(8 * t)},0.6,0.3,0,0,0,0.01,0,0,0,0,0,0,0,0,0,238,0,0,0,"
                f"{k // 40 % 2},0.3,0,0,{int(1.0 <= t < 1.2)}\n")
with open(os.path.join(srb, "walk_steps.csv"), "w") as f:
    f.write("t,foot,x,y,z,ref_x,ref_y,ref_z\n0.4,0,0.12,-0.1,0,0.11,-0.1,0\n0.8,1,0.24,0.1,0,0.23,0.1,0\n")
with open(os.path.join(srb, "walk_meta.txt"), "w") as f:
    f.write("fell 0\nfall_time 0\nfall_reason none\n")
out = os.path.join(work, "srb")
rc, so, se = plot(srb, out)
check(rc == 0, f"stride-plot on an SRB folder exits 0 (got {rc}: {se.strip()})")
index = expect_set(out, "walk")
check(any("per-solve" in n for n in index["walk_solve_times.png"]), "the SRB solve-time plot says why it is empty")

# 4. bad input: one line naming the file and the field, exit 2
bad = os.path.join(work, "bad_run")
shutil.copytree(run, bad)
with open(os.path.join(bad, "footsteps_planned.csv"), "w") as f:
    f.write("time,foot,x,y\n0.5,right,0.2,-0.1\n")
rc, so, se = plot(bad, os.path.join(work, "bad"))
check(rc == 2, f"a malformed footsteps_planned.csv exits 2 (got {rc})")
check("footsteps_planned.csv:2: column 'foot' = 'right': not a number" in se and se.count("\n") == 1,
      f"the message names file, line, column and value on one line (got {se!r})")
rc, so, se = plot(os.path.join(work, "no_such_run"), os.path.join(work, "bad"))
check(rc == 2 and "not a folder" in se, f"a missing folder exits 2 naming it (got {rc}, {se!r})")
os.makedirs(os.path.join(work, "empty"))
rc, so, se = plot(os.path.join(work, "empty"), os.path.join(work, "bad"))
check(rc == 2 and "no run log" in se, f"a folder without a log exits 2 (got {rc}, {se!r})")

print(f"stride-plot test: {'FAILED' if failures else 'passed'} ({len(failures)} failures)")
sys.exit(1 if failures else 0)
