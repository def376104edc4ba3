#!/usr/bin/env bash
# stride-campaign with real runs:
#   1. the paper's push (-50 N, 20 N m) with full logs, the services as processes over DDS in
#      lockstep (each run in its own network namespace, 2 at once): the paper's claims at that
#      point (the MPC survives; WMG, H-LIP and the TSC alone fall), and the figures command writes
#      Figs. 2, 4 and 5;
#   2. a small region of the TSC alone in stride-sim (4 rays, resolution 0.5: 10 runs), interrupted after its first results and
#      resumed: the second invocation runs only what the first did not finish, the table has every
#      run once, the summary has an area, the F_x intercepts and the outcome at (-50, 20);
#   3. bad arguments exit 2 with one line naming the option and value.
#   test_campaign.sh BIN_DIR WORK_DIR
set -euo pipefail
bin="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work"
campaign="$bin/stride-campaign"
fail() { echo "FAIL: $*" >&2; exit 1; }

# 1. the paper's push, full logs, over DDS (launch.sh, each run in its own network namespace), for
#    the TSC alone, the MPC and the two baselines; then the figures
"$campaign" push --controllers tsc,mpc,wmg,hlip --runner launch --out "$work/push" \
  2>"$work/push.err" >"$work/push.out" || { cat "$work/push.err"; fail "push"; }
cat "$work/push.out"
for claim in "tsc falls" "mpc survives" "wmg falls" "hlip falls"; do
  grep -q "PASS: $claim under (-50 N, 20 N m)" "$work/push.out" || fail "claim '$claim'"
done
python3 - "$work/push/push_paper.json" <<'PY' || fail "push result"
import json, sys
runs = {r["controller"]: r for r in json.load(open(sys.argv[1]))}
for c, r in runs.items():
    assert r["status"] == "ok" and r["runner"] == "launch", r
    assert r["sim_time_s"] > 6.4, r             # full log: the run went on to the end
r = runs["tsc"]
assert r["survived"] is False and 1.0 < r["fall_time_s"] < 4.0, r   # measured 3.08 s
r = runs["mpc"]
assert r["survived"] and r["min_torso_height_m"] > 0.55, r          # measured 0.605 m
for c in ("wmg", "hlip"):                                           # measured 3.49 s, 4.80 s
    assert runs[c]["survived"] is False and 1.5 < runs[c]["fall_time_s"] < 6.0, runs[c]
print("push: " + ", ".join(f"{c} {'survived' if r['survived'] else 'fell at %.2f s' % r['fall_time_s']}"
                           for c, r in runs.items()))
PY
"$campaign" figures --out "$work/push" >"$work/fig.out" 2>&1 || { cat "$work/fig.out"; fail "figures"; }
for f in fig2_push_snapshots.png fig4_pitch_height.png fig5_region.png; do
  [[ -s "$work/push/$f" ]] || fail "figure $f missing"
done

# 2. region, interrupted and resumed
region=("$campaign" region --controllers tsc --rays 4 --resolution 0.5 --out "$work/region")
mkdir -p "$work/region/runs"
setsid "${region[@]}" >"$work/region1.out" 2>"$work/region1.err" &
pid=$!
for _ in $(seq 1 600); do
  n=$(find "$work/region/runs" -name result.json | wc -l)
  if ((n >= 3)); then break; fi
  if ! kill -0 "$pid" 2>/dev/null; then break; fi
  sleep 0.1
done
kill -INT -- "-$pid" 2>/dev/null || true
wait "$pid" || true
# finished = a stored result marked ok (an error result is run again, by design)
first=$(find "$work/region/runs" -name result.json -exec grep -l '"status": "ok"' {} + | wc -l)
((first >= 3)) || { cat "$work/region1.err"; fail "the first invocation finished only $first runs"; }
((first < 10)) || fail "the interruption came too late ($first runs done)"
"${region[@]}" >"$work/region2.out" 2>"$work/region2.err" || { cat "$work/region2.err"; fail "resume"; }
stored=$(grep -c "(stored)" "$work/region2.err" || true)
fresh=$(grep -c "s wall" "$work/region2.err" || true)
echo "resume: $first runs done before the interruption; $stored stored and $fresh fresh after"
((fresh + first <= 10 + 1)) || fail "resumed campaign re-ran finished runs ($fresh fresh after $first)"
((stored >= first)) || fail "resumed campaign did not reuse the $first finished runs"
grep -q "PASS: the TSC alone falls under (-50 N, 20 N m)" "$work/region2.out" ||
  { cat "$work/region2.out"; fail "claim line"; }
python3 - "$work/region" <<'PY' || fail "region summary"
import csv, json, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/results.csv")))
keys = [(r["fx"], r["tau"]) for r in rows]
assert len(rows) == 10 and len(set(keys)) == 10, keys     # origin, cross, 4 rays x 2
s = json.load(open(d + "/region_summary.json"))["summaries"][0]
assert s["complete"] and s["origin_survived"], s
assert s["paper_push"]["survived"] is False, s
assert s["area_N_Nm"] > 0.0, s
neg, pos = s["fx_intercept_negative"], s["fx_intercept_positive"]
assert neg["fx"] < 0 < pos["fx"], (neg, pos)
print(f"region (4 rays, resolution 0.5): area {s['area_N_Nm']:.1f} N N m, intercepts "
      f"{neg['fx']:+.1f} / {pos['fx']:+.1f} N")
PY

# 3. bad input
set +e
out=$("$campaign" region --controllers tsc --rays 2 --out "$work/bad" 2>&1); code=$?
[[ $code -eq 2 && "$out" == *"--rays = 2"* ]] || fail "bad --rays: exit $code: $out"
out=$("$campaign" grid --controllers tsc --fx 5:1:1 --out "$work/bad" 2>&1); code=$?
[[ $code -eq 2 && "$out" == *"--fx = '5:1:1'"* ]] || fail "bad --fx: exit $code: $out"
out=$("$campaign" region --controllers mpc,wmg,foo --out "$work/bad" 2>&1); code=$?
[[ $code -eq 2 && "$out" == *"unknown controller 'foo'"* ]] || fail "unknown controller: exit $code: $out"
set -e
echo "test_campaign: ok"
