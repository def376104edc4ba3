#!/usr/bin/env bash
# Restart policies of deploy/launch.sh (deploy/lib/supervise.sh) and its --faults option, with
# stand-in services (small bash scripts in a temporary bin folder):
#   bad --restart / --restart-backoff / --faults input: one line, exit 2, nothing started;
#   on-failure restarts a failing service with a doubling back-off while the others keep running,
#   and reports which service ended, how, and what was done; a clean exit is not restarted;
#   the limit of restarts in a row stops the run with the failure; always restarts a clean exit;
#   a service killed with SIGKILL is restarted and the run still stops cleanly;
#   --faults reaches every service as $STRIDE_LINK_FAULTS.
#   usage: test_launch_restart.sh BIN_DIR   (BIN_DIR holds stride-link-faults)
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
launch="$here/../../deploy/launch.sh"
real_bin="$(cd "${1:?usage: test_launch_restart.sh BIN_DIR}" && pwd)"
work="$(mktemp -d "${TMPDIR:-/tmp}/stride-restart-test.XXXXXX")"
trap 'rm -rf "$work"' EXIT
bin="$work/bin"
mkdir -p "$bin"
ln -s "$real_bin/stride-link-faults" "$bin/stride-link-faults"
cat >"$bin/stride-sleeper" <<'SVC'
#!/usr/bin/env bash
echo "started: faults=${STRIDE_LINK_FAULTS:-none}"
trap 'echo "got SIGTERM"; exit 0' TERM
while :; do sleep 0.05; done
SVC
# fails (exit 3) on its first two starts, then runs like the sleeper
cat >"$bin/stride-flaky" <<'SVC'
#!/usr/bin/env bash
n=$(($(cat "$STRIDE_LOG_DIR/flaky.count" 2>/dev/null || echo 0) + 1))
echo "$n" >"$STRIDE_LOG_DIR/flaky.count"
echo "flaky start $n"
if ((n <= 2)); then sleep 0.2; exit 3; fi
trap 'exit 0' TERM
while :; do sleep 0.05; done
SVC
cat >"$bin/stride-crasher" <<'SVC'
#!/usr/bin/env bash
sleep 0.1
exit 3
SVC
cat >"$bin/stride-finisher" <<'SVC'
#!/usr/bin/env bash
echo "finisher start"
sleep 0.2
exit 0
SVC
chmod +x "$bin"/stride-*

failures=0
check() { # check NAME CONDITION-STATUS
  if [[ "$2" == 0 ]]; then echo "ok   - $1"; else echo "FAIL - $1"; failures=$((failures + 1)); fi
}
expect_error() { # expect_error NAME NEEDLE ARGS...
  local name="$1" needle="$2" out status
  shift 2
  out="$("$launch" --bin "$bin" --logs "$work/never" "$@" 2>&1)"
  status=$?
  [[ $status -eq 2 && "$out" == *"$needle"* && ! -e "$work/never" ]]
  check "$name (exit $status: $out)" $?
}

expect_error "unknown restart policy" "unknown policy 'sometimes'" --services sleeper --restart sleeper=sometimes
expect_error "restart of an unlisted service" "'mpc' is not one of the services" --services sleeper --restart mpc=always
expect_error "bad restart limit" "bad restart limit 'many'" --services sleeper --restart on-failure:many
expect_error "bad back-off" "--restart-backoff 'soon'" --services sleeper --restart on-failure --restart-backoff soon
expect_error "back-off longer than its maximum" "longer than the maximum" --services sleeper --restart-backoff 5:1
expect_error "bad link faults: the parser's line" \
  "--faults:1: stride/locomotion_plan.loss = '2': expected a probability in [0, 1]" \
  --services sleeper --faults 'stride/locomotion_plan: {loss: 2}'
expect_error "unknown topic in link faults" "stride/nope: unknown topic" --services sleeper --faults 'stride/nope: {loss: 0.1}'

# on-failure: flaky fails twice and is restarted after 0.1 s, then 0.2 s; the sleeper runs on
"$launch" --bin "$bin" --logs "$work/flaky" --services sleeper,flaky --restart flaky=on-failure \
  --restart-backoff 0.1 \
  --faults 'stride/locomotion_plan: {delay_ms: 20, loss: 0.1}' --faults 'seed: 3' >"$work/flaky.out" 2>&1 &
launcher=$!
# stop it once the third start is running (not after a fixed time: a loaded machine starts slowly)
for _ in $(seq 400); do grep -q "flaky start 3" "$work/flaky/flaky.log" 2>/dev/null && break; sleep 0.05; done
sleep 0.3
kill -TERM "$launcher"
wait "$launcher"
status=$?
log="$work/flaky/launch.log"
check "a run whose failures were restarted ends cleanly (exit $status)" "$status"
grep -q "flaky (pid [0-9]*) exited on its own: exit status 3 after 0\.[0-9] s; restart policy on-failure: restart 1 of 5 in a row, in 0.1 s" "$log"
check "the first failure is reported: which service, how, what is done" $?
grep -q "restart policy on-failure: restart 2 of 5 in a row, in 0.2 s" "$log"
check "the back-off doubles" $?
[[ "$(grep -c "restarted flaky" "$log")" == 2 && "$(cat "$work/flaky/flaky.count")" == 3 ]]
check "flaky was started three times" $?
[[ "$(grep -c "started: " "$work/flaky/sleeper.log")" == 1 ]]
check "the other service ran on, untouched" $?
grep -q "restarts: flaky 2 (it ended: exit status 3, exit status 3)" "$log"
check "the summary lists the restarts" $?
grep -q "flaky start 1" "$work/flaky/flaky.log" && grep -q "flaky start 3" "$work/flaky/flaky.log"
check "the restarted service's log is appended to" $?
grep -q "started: faults=stride/locomotion_plan: {delay_ms: 20, loss: 0.1}" "$work/flaky/sleeper.log" &&
  grep -qx "seed: 3" "$work/flaky/sleeper.log"
check "--faults reach the service as STRIDE_LINK_FAULTS, one option per line" $?

# the limit of restarts in a row: the run stops with the failure
"$launch" --bin "$bin" --logs "$work/limit" --services sleeper,crasher --restart crasher=on-failure:2 \
  --restart-backoff 0.05:0.08 >"$work/limit.out" 2>&1
status=$?
check "a failure past the limit becomes the launcher's status (got $status)" $((status != 3))
grep -q "restart 2 of 2 in a row, in 0.08 s" "$work/limit/launch.log"
check "the back-off stops at its maximum" $?
grep -q "crasher (pid [0-9]*) exited on its own: exit status 3 after 0\.[0-9] s; restart policy on-failure: limit of 2 restarts in a row reached; stopping the others" \
  "$work/limit/launch.log"
check "reaching the limit is reported" $?
grep -q "got SIGTERM" "$work/limit/sleeper.log"
check "and the others are stopped" $?

# on-failure does not restart a clean exit; always does, up to its limit
"$launch" --bin "$bin" --logs "$work/clean" --services sleeper,finisher --restart on-failure >"$work/clean.out" 2>&1
status=$?
check "a clean exit under on-failure ends the run with 0 (got $status)" "$status"
grep -q "a clean exit is not restarted; stopping the others" "$work/clean/launch.log"
check "and says so" $?
"$launch" --bin "$bin" --logs "$work/always" --services sleeper,finisher --restart finisher=always:2 \
  --restart-backoff 0.05 >"$work/always.out" 2>&1
status=$?
[[ $status -eq 0 && "$(grep -c "finisher start" "$work/always/finisher.log")" == 3 ]]
check "always restarts a clean exit, up to its limit (exit $status)" $?

# SIGKILL: restarted with a new pid; SIGTERM to the launcher then stops everything cleanly
"$launch" --bin "$bin" --logs "$work/kill" --services sleeper --restart sleeper=on-failure \
  --restart-backoff 0.1 >"$work/kill.out" 2>&1 &
launcher=$!
for _ in $(seq 100); do grep -q "started" "$work/kill/sleeper.log" 2>/dev/null && break; sleep 0.05; done
first="$(awk '$1 == "sleeper" { p = $2 } END { print p }' "$work/kill/launch.pids")"
kill -KILL "$first"
for _ in $(seq 100); do [[ "$(grep -c "started:" "$work/kill/sleeper.log")" == 2 ]] && break; sleep 0.05; done
second="$(awk '$1 == "sleeper" { p = $2 } END { print p }' "$work/kill/launch.pids")"
[[ -n "$second" && "$second" != "$first" ]] && kill -0 "$second" 2>/dev/null
check "a service killed by SIGKILL is restarted (pid $first -> $second)" $?
grep -q "sleeper (pid $first) exited on its own: killed by SIGKILL after" "$work/kill/launch.log"
check "the signal is reported" $?
kill -TERM "$launcher"
wait "$launcher"
status=$?
check "SIGTERM after a restart stops everything cleanly (exit $status)" "$status"
! kill -0 "$second" 2>/dev/null
check "no service process is left" $?

exit $((failures > 0))
