# shellcheck shell=bash
# Shared helpers of the stride deploy scripts: messages, argument checks, process bookkeeping.
# Sourced, never executed. Every function is prefixed `stride_` so sourcing it pollutes nothing.

# the prefix of every message, set by the sourcing script
STRIDE_LOG_TAG="${STRIDE_LOG_TAG:-stride}"

stride_log() { printf '%s: %s\n' "$STRIDE_LOG_TAG" "$*" >&2; }

# One line naming the culprit, then exit non-zero (2: usage error, the convention of getopt tools).
stride_die() {
  local code=2
  if [[ "$1" =~ ^[0-9]+$ ]]; then
    code="$1"
    shift
  fi
  printf '%s: error: %s\n' "$STRIDE_LOG_TAG" "$*" >&2
  exit "$code"
}

# The vendors a *process* can use. "inproc" carries the bus inside one process only, so a launcher
# that starts separate processes rejects it with a reason.
stride_check_vendor() {
  local vendor="$1" where="$2"
  case "$vendor" in
    fast | cyclone) return 0 ;;
    inproc) stride_die "$where: vendor 'inproc' only works inside one process; use fast or cyclone" ;;
    *) stride_die "$where: unknown DDS vendor '$vendor' (expected fast or cyclone)" ;;
  esac
}

# DDS domain ids: RTPS maps domain d to UDP port 7400 + 250 d + ..., which must stay below 65536.
STRIDE_DOMAIN_MAX=232
stride_check_domain() {
  local domain="$1" where="$2"
  if ! [[ "$domain" =~ ^[0-9]+$ ]] || ((10#$domain > STRIDE_DOMAIN_MAX)); then
    stride_die "$where: bad DDS domain id '$domain' (expected an integer in 0..$STRIDE_DOMAIN_MAX)"
  fi
}

# Service names become binary names (stride-<name>) and log file names: keep them tame.
stride_check_service_name() {
  local name="$1"
  if ! [[ "$name" =~ ^[a-z][a-z0-9_-]{0,31}$ ]]; then
    stride_die "bad service name '$name' (lowercase letters, digits, '-' and '_', starting with a letter)"
  fi
}

# True while pid is alive and not a zombie waiting to be reaped.
stride_is_running() {
  local pid="$1" stat
  kill -0 "$pid" 2>/dev/null || return 1
  if [[ -r "/proc/$pid/stat" ]]; then
    read -r stat <"/proc/$pid/stat" || return 1
    # field 3 is the state; the command name in field 2 is parenthesised and may contain spaces
    stat="${stat##*) }"
    [[ "${stat:0:1}" != "Z" ]] || return 1
  fi
  return 0
}

# Splits "a,b,c" into the named array, dropping empty items.
stride_split_csv() {
  local -n out_array="$1"
  local item
  local IFS=','
  out_array=()
  for item in $2; do
    [[ -n "$item" ]] && out_array+=("$item")
  done
  return 0
}

# Human-readable description of a wait status.
stride_describe_status() {
  local status="$1"
  if ((status > 128 && status < 128 + 65)); then
    local sig
    sig="$(kill -l "$((status - 128))" 2>/dev/null || echo "$((status - 128))")"
    printf 'killed by SIG%s' "$sig"
  else
    printf 'exit status %d' "$status"
  fi
}
