#!/usr/bin/env bash
# Crash reports of deploy/launch.sh (issue #16 §1, docs/deploy.md "The run summary"), with stand-in
# services: which service died, how (its exit status, or the signal: SIGSEGV, SIGABRT sent by
# pid, as a crash would), and what the launcher did (restarted it, or stopped the run), with and
# without a restart policy, in launch.log and in LOGS/launch_summary.json.
#   usage: test_launch_crashes.sh
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
launch="$here/../../deploy/launch.sh"
work="$(mktemp -d "${TMPDIR:-/tmp}/stride-crash-test.XXXXXX")"
trap 'rm -rf "$work"' EXIT
bin="$work/bin"
mkdir -p "$bin"
cat >"$bin/stride-sleeper" <<'SVC'
#!/usr/bin/env bash
echo "sleeper started"
trap 'echo "got SIGTERM"; exit 0' TERM
while :; do sleep 0.05; done
SVC
# a real process to send a signal to (no core file: a crash's signal, not its dump)
cat >"$bin/stride-victim" <<'SVC'
#!/usr/bin/env bash
echo "victim started"
ulimit -c 0
exec sleep 1000
SVC
cat >"$bin/stride-failer" <<'SVC'
#!/usr/bin/env bash
echo "failer started"
sleep 0.2
exit 7
SVC
chmod +x "$bin"/stride-*

failures=0
check() { # check NAME CONDITION-STATUS
  if [[ "$2" == 0 ]]; then echo "ok   - $1"; else echo "FAIL - $1"; failures=$((failures + 1)); fi
}
# summary_is FILE PYTHON-EXPRESSION: true when the expression holds for s = the summary's JSON
summary_is() {
  python3 - "$1" "$2" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
def exits(name):
    return [e for e in s["services"][name]["events"] if e["event"] == "exit"]
ok = eval(sys.argv[2])
if not ok:
    print(json.dumps(s, indent=1))
sys.exit(0 if ok else 1)
PY
}
# start_and_kill NAME SIGNAL ARGS...: the launcher in the background, SIGNAL to the victim's pid
# (from launch.pids) once it runs; sets launcher (its pid) and victim (the pid killed)
start_and_kill() {
  local name="$1" signal="$2"
  shift 2
  "$launch" --bin "$bin" --logs "$work/$name" --services sleeper,victim "$@" >"$work/$name.out" 2>&1 &
  launcher=$!
  for _ in $(seq 400); do grep -q "victim started" "$work/$name/victim.log" 2>/dev/null && break; sleep 0.05; done
  victim="$(awk '$1 == "victim" { p = $2 } END { print p }' "$work/$name/launch.pids")"
  # once it is the real process (past the stand-in's exec)
  for _ in $(seq 400); do [[ "$(cat "/proc/$victim/comm" 2>/dev/null)" == sleep ]] && break; sleep 0.05; done
  kill "-$signal" "$victim"
}

# SIGSEGV without a restart policy: the run stops with the crash's status, the others stopped
start_and_kill segv SEGV
wait "$launcher"
status=$?
log="$work/segv/launch.log" summary="$work/segv/launch_summary.json"
check "a crash without a policy is the launcher's status (128 + 11, got $status)" $((status != 139))
grep -q "victim (pid $victim) exited on its own with killed by SIGSEGV; stopping the others" "$log"
check "launch.log: which service, how (the signal), what was done" $?
grep -q "done, with a failure (killed by SIGSEGV)" "$log"
check "launch.log: the run failed, and of what" $?
summary_is "$summary" "s['exit_status'] == 139 and s['stop_reason'] == 'victim exited' and \
  exits('victim') == [e for e in exits('victim') if e['signal'] == 'SIGSEGV' and e['exit_status'] is None \
  and e['how'] == 'killed by SIGSEGV' and e['action'] == 'stop_run' and e['pid'] == $victim] and \
  len(exits('victim')) == 1 and exits('sleeper')[0]['action'] == 'stopped' and \
  exits('sleeper')[0]['exit_status'] == 0 and s['services']['victim']['starts'] == 1"
check "launch_summary.json: the crash (signal, pid, stop_run) and the others stopped cleanly" $?

# SIGABRT under on-failure: restarted after the back-off; the run then stops cleanly on SIGTERM
start_and_kill abrt ABRT --restart victim=on-failure:1 --restart-backoff 0.1
first="$victim"
for _ in $(seq 200); do [[ "$(grep -c "victim started" "$work/abrt/victim.log")" == 2 ]] && break; sleep 0.05; done
kill -TERM "$launcher"
wait "$launcher"
status=$?
log="$work/abrt/launch.log" summary="$work/abrt/launch_summary.json"
check "a restarted crash, then a requested stop: exit 0 (got $status)" "$status"
grep -q "victim (pid $first) exited on its own: killed by SIGABRT after [0-9.]* s; restart policy on-failure: restart 1 of 1 in a row, in 0.1 s" "$log" &&
  grep -q "restarted victim (pid" "$log" && grep -q "restarts: victim 1 (it ended: killed by SIGABRT)" "$log"
check "launch.log: the signal, the restart and the restart count" $?
summary_is "$summary" "s['exit_status'] == 0 and s['services']['victim']['starts'] == 2 and \
  s['services']['victim']['restarts'] == 1 and s['services']['victim']['policy'] == 'on-failure' and \
  exits('victim')[0]['signal'] == 'SIGABRT' and exits('victim')[0]['action'] == 'restart' and \
  exits('victim')[0]['restart_in_s'] == 0.1 and exits('victim')[0]['pid'] == $first and \
  exits('victim')[1]['action'] == 'stopped' and exits('victim')[1]['pid'] != $first and \
  [e['event'] for e in s['services']['victim']['events']] == ['start', 'exit', 'start', 'exit']"
check "launch_summary.json: the crash, the restart, the second run stopped" $?

# an exit status without a policy: the run stops with it
"$launch" --bin "$bin" --logs "$work/exit" --services sleeper,failer >"$work/exit.out" 2>&1
status=$?
check "an exit status 7 without a policy is the launcher's status (got $status)" $((status != 7))
grep -q "failer (pid [0-9]*) exited on its own with exit status 7; stopping the others" "$work/exit/launch.log"
check "launch.log: which service and its exit status" $?
summary_is "$work/exit/launch_summary.json" "s['exit_status'] == 7 and exits('failer')[0]['exit_status'] == 7 \
  and exits('failer')[0]['signal'] is None and exits('failer')[0]['action'] == 'stop_run' and \
  exits('failer')[0]['ran_s'] > 0.1"
check "launch_summary.json: the exit status, stop_run" $?

# an exit status under on-failure:1: restarted once, then the limit stops the run
"$launch" --bin "$bin" --logs "$work/limit" --services sleeper,failer --restart failer=on-failure:1 \
  --restart-backoff 0.1 >"$work/limit.out" 2>&1
status=$?
check "past the limit the exit status is the launcher's (got $status)" $((status != 7))
grep -q "restart policy on-failure: limit of 1 restarts in a row reached; stopping the others" "$work/limit/launch.log"
check "launch.log: the limit reached" $?
summary_is "$work/limit/launch_summary.json" "s['exit_status'] == 7 and \
  [e['action'] for e in exits('failer')] == ['restart', 'stop_run'] and \
  s['services']['failer']['starts'] == 2 and s['services']['failer']['restarts'] == 1"
check "launch_summary.json: restart, then stop_run" $?

exit $((failures > 0))
