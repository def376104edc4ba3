#!/usr/bin/env bash
# deploy/launch.sh --restart with the real services: the whole-body controller is killed with
# SIGKILL under a standing plant in lockstep; the launcher reports it and starts it again, the
# plant waits for the command (lockstep.timeout_s) and the run finishes its 6 s standing, upright.
#   usage: test_restart_stack.sh BIN_DIR DOMAIN
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="$(cd "${1:?usage: test_restart_stack.sh BIN_DIR DOMAIN}" && pwd)"
domain="${2:?usage: test_restart_stack.sh BIN_DIR DOMAIN}"
work="$(mktemp -d "${TMPDIR:-/tmp}/stride-restart-stack.XXXXXX")"
trap 'rm -rf "$work"' EXIT
failures=0
check() {
  if [[ "$2" == 0 ]]; then echo "ok   - $1"; else echo "FAIL - $1"; failures=$((failures + 1)); fi
}

logs="$work/run"
"$root/deploy/launch.sh" --bin "$bin" --services plant,wbc --restart wbc=on-failure --restart-backoff 0.2 \
  --scenario "$root/deploy/scenarios/default.yaml" --arg plant=--duration=6 --domain "$domain" \
  --logs "$logs" --grace 3 >"$work/launch.out" 2>&1 &
launcher=$!
# kill the controller once the plant has run a while on its commands (the CSV grows past 1 s of sim)
first=""
for _ in $(seq 600); do
  if [[ -f "$logs/default.csv" ]] && (($(wc -l <"$logs/default.csv") > 1000)); then
    first="$(awk '$1 == "wbc" { p = $2 } END { print p }' "$logs/launch.pids")"
    break
  fi
  sleep 0.05
done
[[ -n "$first" ]]
check "the stack ran 1 s of sim time within 30 s" $?
ticks_at_kill="$(wc -l <"$logs/default.csv" 2>/dev/null || echo 0)"
[[ -n "$first" ]] && kill -KILL "$first"
wait "$launcher"
status=$?
check "the launcher exits 0 after a restarted failure (got $status)" "$status"
grep -q "wbc (pid $first) exited on its own: killed by SIGKILL after .* restart 1 of 5 in a row, in 0.2 s" "$logs/launch.log"
check "the launcher reports the SIGKILL and what it does" $?
grep -q "restarted wbc (pid [0-9]*" "$logs/launch.log"
check "the controller is started again" $?
summary="$logs/default_summary.json"
grep -q '"end_reason": "duration"' "$summary" && grep -q '"fell": false' "$summary" &&
  grep -q '"sim_time_s": 6.0' "$summary"
check "the plant finishes its 6 s standing, upright (killed after $((ticks_at_kill - 1)) ticks)" $?
grep -q "restarts: wbc 1 (it ended: killed by SIGKILL)" "$logs/launch.log"
check "the summary lists the restart" $?
if ((failures > 0)); then tail -n 20 "$logs/launch.log" "$logs/plant.log" "$logs/wbc.log" 2>/dev/null | sed 's/^/    /'; fi
exit $((failures > 0))
