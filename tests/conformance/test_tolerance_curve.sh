#!/usr/bin/env bash
# deploy/tolerance_curve.py against a stand-in launcher that plays a stack with a known tolerance
# (it survives up to 40 ms of plan delay and up to 20 % loss of either kind, and writes the plant
# summary and a fault report as the services do): the table names those limits and the goal, a
# point without a fault report is marked "not applied" and never counted as survived, and the plot
# is written.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
script="$here/../../deploy/tolerance_curve.py"
work="$(mktemp -d "${TMPDIR:-/tmp}/stride-tolerance-test.XXXXXX")"
trap 'rm -rf "$work"' EXIT
cat >"$work/fake_launch.sh" <<'FAKE'
#!/usr/bin/env bash
# parses what tolerance_curve.py passes; the plant "falls" past 40 ms or 20 % loss
logs="" faults=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --logs) logs="$2"; shift 2 ;;
    --faults) faults="$2"; shift 2 ;;
    *) shift ;;
  esac
done
mkdir -p "$logs"
delay="$(sed -n 's/.*delay_ms: \([0-9.]*\).*/\1/p' <<<"$faults")"
loss="$(sed -n 's/.*loss: \([0-9.]*\).*/\1/p' <<<"$faults")"
fell=false
awk -v d="${delay:-0}" -v l="${loss:-0}" 'BEGIN { exit !(d > 40 || l > 0.2) }' && fell=true
printf 'time,base_x\n1.0,0.0\n3.0,0.8\n' >"$logs/run.csv"
cat >"$logs/run_summary.json" <<JSON
{"end_reason": "duration", "fell": $fell, "sim_time_s": 3.0, "min_torso_height_m": 0.6, "csv": "$logs/run.csv"}
JSON
# the 30 ms point "forgets" its report: its faults count as not applied
[[ "$delay" == 30 ]] && exit 0
cat >"$logs/faults-wbc.json" <<JSON
{"service":"wbc","links":[{"spec":{"topic":"stride/locomotion_plan"},"counters":{"offered":100,"delivered":90,"dropped_loss":10}}]}
JSON
FAKE
chmod +x "$work/fake_launch.sh"
failures=0
check() {
  if [[ "$2" == 0 ]]; then echo "ok   - $1"; else echo "FAIL - $1"; failures=$((failures + 1)); fi
}
/usr/bin/python3 "$script" --launch "$work/fake_launch.sh" --scenario "$here/../../deploy/scenarios/default.yaml" \
  --delays 0,10,20,30,40,50,60 --losses 0,0.1,0.2,0.3 --vx 0.4 --out "$work/out" >"$work/out.txt" 2>&1
status=$?
check "the sweep runs (exit $status)" "$status"
table="$work/out/table.md"
grep -q "largest delay survived at zero loss: 60 (ms)" "$table"
check "a point without a fault report is not counted (30 ms missing, so 60 ms is not the limit)" $((! $?))
grep -q "largest delay survived at zero loss: 40 (ms)" "$table"
check "the largest delay survived is 40 ms" $?
grep -q "largest bernoulli loss survived at zero delay: 0.2" "$table" &&
  grep -q "largest bursty loss survived at zero delay: 0.2" "$table"
check "the largest loss survived is 20 % for both kinds" $?
grep -q "goal 20 ms one-way with 10 % loss: yes" "$table"
check "the goal point is reported" $?
grep -q "| 30 | 0 | none | off | not applied |" "$table"
check "the 30 ms point is marked not applied" $?
grep -q "| 0 | 0.1 | bursty | off | yes | yes | duration | 0.6 | 0.0 |" "$table"
check "velocity error against --vx (0.4 m/s commanded, 0.4 m/s travelled)" $?
[[ -s "$work/out/tolerance.png" && -s "$work/out/points.csv" ]]
check "the plot and the CSV are written" $?
out="$(/usr/bin/python3 "$script" --losses 0,1.5 2>&1)"
[[ $? -eq 2 && "$out" == *"--losses '1.5': expected a probability in [0, 1)"* ]]
check "a bad sweep value is refused with exit 2 ($out)" $?
((failures > 0)) && cat "$work/out.txt"
exit $((failures > 0))
