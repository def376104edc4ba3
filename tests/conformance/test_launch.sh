#!/usr/bin/env bash
# Tests of deploy/launch.sh with stand-in services (small bash scripts in a temporary bin folder):
# bad input gets a one-line error and exit 2 before anything starts; one service dying stops the
# others and its status becomes the launcher's; SIGTERM stops everything cleanly (exit 0); a
# service that ignores SIGTERM is killed after the grace period; vendor and domain reach each
# service as flags and environment.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
launch="$here/../../deploy/launch.sh"
work="$(mktemp -d "${TMPDIR:-/tmp}/stride-launch-test.XXXXXX")"
trap 'rm -rf "$work"' EXIT
bin="$work/bin"
mkdir -p "$bin"
cat >"$bin/stride-sleeper" <<'SVC'
#!/usr/bin/env bash
echo "args: $*"
echo "env: dds=$STRIDE_DDS domain=$STRIDE_DOMAIN service=$STRIDE_SERVICE"
trap 'echo "got SIGTERM"; exit 0' TERM
while :; do sleep 0.05; done
SVC
cat >"$bin/stride-crasher" <<'SVC'
#!/usr/bin/env bash
sleep 0.3
echo "crasher: giving up" >&2
exit 3
SVC
cat >"$bin/stride-stubborn" <<'SVC'
#!/usr/bin/env bash
trap '' TERM
while :; do sleep 0.05; done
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

expect_error "unknown service" "unknown service(s): nosuch" --services sleeper,nosuch
expect_error "unknown vendor" "unknown DDS vendor 'opendds'" --services sleeper --dds opendds
expect_error "inproc is one process only" "only works inside one process" --services sleeper --dds inproc
expect_error "per-service vendor of an unlisted service" "'wbc' is not one of the services" \
  --services sleeper --dds wbc=fast
expect_error "domain out of range" "bad DDS domain id '233'" --services sleeper --domain 233
expect_error "domain not a number" "bad DDS domain id 'seven'" --services sleeper --domain seven
expect_error "no services" "no services given" --dds fast
expect_error "unreadable scenario" "cannot read file" --services sleeper --scenario "$work/none.yaml"
expect_error "unknown option" "unknown option '--frobnicate'" --services sleeper --frobnicate

# one service dies: the others are stopped, the launcher exits with its status
"$launch" --bin "$bin" --logs "$work/crash" --services sleeper,crasher \
  --dds cyclone,sleeper=fast --domain 7 >"$work/crash.out" 2>&1
status=$?
check "a dying service's status becomes the launcher's (got $status)" $((status != 3))
grep -q "got SIGTERM" "$work/crash/sleeper.log"
check "the surviving service got SIGTERM" $?
grep -q "args: --dds fast --domain 7" "$work/crash/sleeper.log" &&
  grep -q "env: dds=fast domain=7 service=sleeper" "$work/crash/sleeper.log"
check "vendor and domain reach the service as flags and environment" $?

# SIGTERM to the launcher: clean stop, exit 0
"$launch" --bin "$bin" --logs "$work/term" --services sleeper >"$work/term.out" 2>&1 &
launcher=$!
for _ in $(seq 100); do
  grep -q "got\|args:" "$work/term/sleeper.log" 2>/dev/null && break
  sleep 0.05
done
kill -TERM "$launcher"
wait "$launcher"
status=$?
check "SIGTERM stops everything cleanly (exit $status)" "$status"
grep -q "got SIGTERM" "$work/term/sleeper.log"
check "the service got SIGTERM" $?
pid="$(awk '$1 == "sleeper" { print $2 }' "$work/term/launch.pids")"
! kill -0 "$pid" 2>/dev/null
check "no service process is left" $?

# a service that ignores SIGTERM is killed after --grace
start=$SECONDS
"$launch" --bin "$bin" --logs "$work/stubborn" --services stubborn,sleeper --duration 0.3 \
  --grace 0.5 >"$work/stubborn.out" 2>&1
status=$?
grep -q "ignored SIGTERM for 0.5 s: SIGKILL" "$work/stubborn/launch.log"
check "a service ignoring SIGTERM is SIGKILLed after the grace period" $?
check "and that counts as a failure (exit $status)" $((status == 0))
check "within a few seconds" $((SECONDS - start > 5))

exit $((failures > 0))
