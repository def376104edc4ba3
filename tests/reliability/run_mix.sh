#!/usr/bin/env bash
# Conformance of a vendor mix of three services plus observers joining and leaving (issue #16 §0):
#
#   run_mix.sh BIN_DIR DOMAIN PLANT_VENDOR MPC_VENDOR WBC_VENDOR
#
# deploy/launch.sh starts stride-plant, stride-mpc and stride-wbc as three processes, each on its
# own vendor, standing on flat ground in realtime mode for kRunSeconds (stand_30s.yaml with
# stop_on_fall off: the MPC beside the standing controller may tip the robot over, and a fallen
# robot must not end the run early). The plant ends the run at its --duration, and the launcher
# then stops the others. Mid-run two observers (stride-topic hz stride/robot_state), one per
# vendor, join and leave again, overlapping, so that up to five participants are on the domain and
# both kinds of observer leave while the services run on. Passes when
#   - the launcher exits 0: every service ran until the end and the controllers exited cleanly on
#     SIGTERM (a service that dies or aborts makes it non-zero, with its log's last lines);
#   - no service log holds an assertion failure, an abort or an uncaught exception;
#   - both observers exit 0 having seen RobotState, at least kMinObserverSamples each, and left
#     while the services still ran;
#   - the plant's summary says it ran its whole duration (end_reason "duration").
# Realtime, not lockstep: in lockstep the plant ignores SIGTERM while it waits for a command that a
# stopped wbc no longer sends, and exits 3 after its 5 s lockstep timeout (reported in issue #16).
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="$1" domain="$2" plant_vendor="$3" mpc_vendor="$4" wbc_vendor="$5"
work="$(mktemp -d "${TMPDIR:-/tmp}/stride-mix.XXXXXX")"
trap 'rm -rf "$work"' EXIT

kRunSeconds=10
# an observer must see the stream flow, not measure it: measured 700-3000 samples in its 3 s on
# this machine at load 14-17, and 12-24 when the load (about 20) starved the plant to 20-40 Hz
kMinObserverSamples=10

other() { [[ "$1" == fast ]] && echo cyclone || echo fast; }
samples() { awk '/samples in/ { gsub("\\(", "", $5); n += $5 } END { print n + 0 }' "$1"; }

scenario="$work/stand_mix.yaml"
sed -e 's/^name: stand_30s/name: stand_mix/' -e 's/stop_on_fall: true/stop_on_fall: false/' \
  "$root/deploy/scenarios/stand_30s.yaml" >"$scenario"
grep -q "stop_on_fall: false" "$scenario" || { echo "FAIL: could not derive $scenario"; exit 1; }

echo "== mix: plant $plant_vendor, mpc $mpc_vendor, wbc $wbc_vendor; domain $domain"
# the launcher's --duration only guards against a hang (the plant ends the run after kRunSeconds of
# sim, about as much wall time; at load 23 on 2 cores the plant ran at 0.3 of real time)
"$root/deploy/launch.sh" --services plant,mpc,wbc \
  --dds "plant=$plant_vendor,mpc=$mpc_vendor,wbc=$wbc_vendor" --domain "$domain" --bin "$bin" \
  --logs "$work/logs" --scenario "$scenario" --arg "plant=--log-dir=$work/run" \
  --arg plant=--mode=realtime --arg "plant=--duration=$kRunSeconds" \
  --duration "$((kRunSeconds + 50))" >"$work/launch.out" 2>&1 &
launcher=$!

# once every service has started: observer A (the plant's vendor) joins 1 s later and stays 3 s;
# observer B (the other vendor) joins 1.5 s after A and stays 3 s; both leave about 5.5 s after
# the last service started, while the plant (10 s of realtime) still runs
obs_a_vendor="$plant_vendor" obs_b_vendor="$(other "$plant_vendor")"
for _ in $(seq 200); do
  grep -q "started wbc" "$work/logs/launch.log" 2>/dev/null && break
  sleep 0.05
done
sleep 1
"$bin/stride-topic" --dds "$obs_a_vendor" --domain "$domain" hz stride/robot_state --window 0.5 \
  --duration 3 >"$work/observer_a.log" 2>&1 &
obs_a=$!
sleep 1.5
"$bin/stride-topic" --dds "$obs_b_vendor" --domain "$domain" hz stride/robot_state --window 0.5 \
  --duration 3 >"$work/observer_b.log" 2>&1 &
obs_b=$!
wait "$obs_a"; obs_a_status=$?
wait "$obs_b"; obs_b_status=$?
kill -0 "$launcher" 2>/dev/null
left_mid_run=$?
wait "$launcher"; launch_status=$?

failures=0
check() { # check DESCRIPTION OK(0|1)
  if [[ "$2" == 0 ]]; then echo "ok   - $1"; else echo "FAIL - $1"; failures=$((failures + 1)); fi
}
check "both observers left while the services were still running" "$left_mid_run"
check "launcher exit status $launch_status (0: every service ran to the end, none died)" "$launch_status"
bad="$(grep -l -E "Assertion|Aborted|terminate called|Segmentation" "$work/logs/"*.log 2>/dev/null |
  xargs -r -n1 basename | tr '\n' ' ')"
[[ -z "$bad" ]]
check "no assertion, abort or uncaught exception in a service log${bad:+ (in: $bad)}" $?
n_a="$(samples "$work/observer_a.log")" n_b="$(samples "$work/observer_b.log")"
((obs_a_status == 0 && n_a >= kMinObserverSamples))
check "observer A ($obs_a_vendor) joined and left: exit $obs_a_status, $n_a samples (>= $kMinObserverSamples)" $?
((obs_b_status == 0 && n_b >= kMinObserverSamples))
check "observer B ($obs_b_vendor) joined and left: exit $obs_b_status, $n_b samples (>= $kMinObserverSamples)" $?
summary="$work/run/stand_mix_summary.json"
end="$(python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(d['end_reason'], d['sim_time_s'], 'fell' if d['fell'] else 'standing')" "$summary" 2>/dev/null)"
[[ "$end" == "duration $kRunSeconds"* ]]
check "the plant ran its whole ${kRunSeconds} s (summary: ${end:-none})" $?

if ((failures > 0)); then
  sed 's/^/launch| /' "$work/launch.out"
  for f in "$work/logs/"*.log "$work/observer_a.log" "$work/observer_b.log"; do
    echo "-- $(basename "$f")"
    tail -n 15 "$f"
  done
fi
exit $((failures > 0))
