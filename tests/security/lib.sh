# shellcheck shell=bash
# Helpers of the security tests (sourced). Every process a test starts is stopped by its pid.
#   sec_setup DIR IDENTITIES         deploy/security/setup.sh into DIR
#   sec_launch_bg NAME ARGS...       deploy/launch.sh in the background; pid in SEC_LAUNCH_PID
#   sec_stop_launch                  SIGTERM to that launcher, then wait for it
#   sec_health DIR DOMAIN VENDOR S [N]  ServiceHealth samples (JSON lines) a monitor sees in S s
#                                    (or until N samples)
#   sec_field FILE SERVICE FIELD     FIELD of the newest ServiceHealth of SERVICE in FILE

sec_failures=0
sec_checks=0
fail() { echo "FAIL: $*"; sec_failures=$((sec_failures + 1)); }
ok() { sec_checks=$((sec_checks + 1)); [[ -z "${1:-}" ]] || echo "  ok: $*"; }
sec_finish() {
  echo "$sec_checks passed, $sec_failures failed"
  ((sec_failures == 0))
}

sec_setup() {
  "$SEC_SRC/deploy/security/setup.sh" --out "$1" --bin "$SEC_BIN" --identities "$2" --quiet
}

SEC_LAUNCH_PID=""
sec_launch_bg() {
  local name="$1"
  shift
  "$SEC_SRC/deploy/launch.sh" --bin "$SEC_BIN" --logs "$SEC_WORK/$name" "$@" \
    >"$SEC_WORK/$name.out" 2>&1 &
  SEC_LAUNCH_PID=$!
}
sec_stop_launch() {
  [[ -n "$SEC_LAUNCH_PID" ]] || return 0
  kill -TERM "$SEC_LAUNCH_PID" 2>/dev/null
  wait "$SEC_LAUNCH_PID" 2>/dev/null
  SEC_LAUNCH_PID=""
}

# ServiceHealth as the monitor identity (read-only) sees it, for S seconds.
sec_health() {
  local dir="$1" domain="$2" vendor="$3" seconds="$4" count="${5:-100000}"
  local -a run=(timeout 60 "$SEC_BIN/stride-topic" echo stride/service_health --dds "$vendor"
    --domain "$domain" --duration "$seconds" --count "$count")
  if [[ -n "$dir" ]]; then
    STRIDE_SECURITY_DIR="$dir" STRIDE_SECURITY_IDENTITY=monitor "${run[@]}" 2>/dev/null
  else
    env -u STRIDE_SECURITY_DIR "${run[@]}" 2>/dev/null
  fi
}

sec_field() {
  python3 - "$1" "$2" "$3" <<'EOF'
import json, sys
path, service, field = sys.argv[1:4]
value = ""
for line in open(path):
    line = line.strip()
    if not line.startswith("{"):
        continue
    try:
        m = json.loads(line)
    except ValueError:
        continue
    if m.get("service") == service:
        value = m.get(field, "")
print(value)
EOF
}

# the work folder goes, unless STRIDE_SECURITY_KEEP=1 (to read the logs of a failed run)
sec_cleanup_work() {
  if [[ "${STRIDE_SECURITY_KEEP:-0}" == 1 ]]; then
    echo "kept $SEC_WORK"
  else
    rm -rf "$SEC_WORK"
  fi
}
