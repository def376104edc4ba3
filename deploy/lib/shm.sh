# shellcheck shell=bash
# Shared-memory transport of one host: which vendors use it, their profiles, and the iceoryx RouDi
# daemon that Cyclone DDS's shared memory needs. Sourced by deploy/launch.sh and the SHM tests;
# needs deploy/lib/common.sh. See docs/deploy.md ("Shared memory").
#
#   stride_shm_parse SPEC               off|fast|cyclone|both: sets STRIDE_SHM_FAST, STRIDE_SHM_CYCLONE
#   stride_shm_env PROFILE_DIR          NAME=value lines that point stride processes (and the
#                                       vendors' own tools) at the loopback profiles with SHM
#   stride_roudi_running                true when a RouDi holds its machine-wide lock
#   stride_roudi_start LOG_FILE         starts iox-roudi (unless one runs already) and waits until
#                                       it accepts clients; sets STRIDE_ROUDI_PID ("" when the
#                                       running RouDi is not ours)
#   stride_roudi_stop                   stops the RouDi we started (by pid), waits for it to go
#
# iceoryx 2.0 (Debian 12) allows one RouDi per machine, not per network namespace: its lock
# (/tmp/iox-unique-roudi.lock), socket (/tmp/roudi) and segments (/dev/shm/iceoryx_mgmt and one
# per user) are machine-wide. A RouDi that is already running is used as it is and left running.

STRIDE_SHM_FAST=0
STRIDE_SHM_CYCLONE=0
STRIDE_ROUDI_PID=""
STRIDE_ROUDI_BIN="${STRIDE_ROUDI_BIN:-iox-roudi}"
STRIDE_ROUDI_LOCK="${STRIDE_ROUDI_LOCK:-/tmp/iox-unique-roudi.lock}"
STRIDE_ROUDI_CONFIG="${STRIDE_ROUDI_CONFIG:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/config/iceoryx_roudi.toml}"
# how long RouDi may take to map its segments and accept clients (it prints a line when it does)
STRIDE_ROUDI_START_TIMEOUT_S="${STRIDE_ROUDI_START_TIMEOUT_S:-10}"

stride_shm_parse() {
  local spec="$1" where="${2:---shm}"
  case "$spec" in
    off | "") STRIDE_SHM_FAST=0 STRIDE_SHM_CYCLONE=0 ;;
    fast) STRIDE_SHM_FAST=1 STRIDE_SHM_CYCLONE=0 ;;
    cyclone) STRIDE_SHM_FAST=0 STRIDE_SHM_CYCLONE=1 ;;
    both | on) STRIDE_SHM_FAST=1 STRIDE_SHM_CYCLONE=1 ;;
    *) stride_die "$where '$spec': expected off, fast, cyclone or both" ;;
  esac
}

stride_shm_env() {
  local dir="$1" fast cyclone
  fast="$dir/fastdds_loopback.xml"
  cyclone="$dir/cyclonedds_loopback.xml"
  ((STRIDE_SHM_FAST)) && fast="$dir/fastdds_shm.xml"
  ((STRIDE_SHM_CYCLONE)) && cyclone="$dir/cyclonedds_shm.xml"
  printf 'STRIDE_FASTDDS_PROFILE=%s\n' "$fast"
  printf 'STRIDE_CYCLONEDDS_PROFILE=%s\n' "$cyclone"
  printf 'FASTRTPS_DEFAULT_PROFILES_FILE=%s\n' "$fast"
  printf 'FASTDDS_DEFAULT_PROFILES_FILE=%s\n' "$fast"
  printf 'CYCLONEDDS_URI=file://%s\n' "$cyclone"
}

stride_roudi_running() {
  [[ -e "$STRIDE_ROUDI_LOCK" ]] || return 1
  # RouDi holds an flock on its lock file while it runs; a stale file can be locked by anyone
  ! flock -n "$STRIDE_ROUDI_LOCK" true 2>/dev/null
}

# Fails (status 1, the reason on stderr) when iox-roudi is missing, exits early or does not come up.
stride_roudi_start() {
  local log_file="$1" deadline pid
  STRIDE_ROUDI_PID=""
  if stride_roudi_running; then
    echo "an iceoryx RouDi is already running on this machine: using it (it is not ours to stop)" >>"$log_file"
    return 0
  fi
  if ! command -v "$STRIDE_ROUDI_BIN" >/dev/null 2>&1; then
    echo "'$STRIDE_ROUDI_BIN' is missing: Cyclone DDS shared memory needs Debian's package iceoryx (deploy/install-deps.sh)" >&2
    return 1
  fi
  [[ -r "$STRIDE_ROUDI_CONFIG" ]] || {
    echo "cannot read the RouDi configuration '$STRIDE_ROUDI_CONFIG'" >&2
    return 1
  }
  # -l info: RouDi prints "RouDi is ready for clients" once it is; -m off: it does not kill clients
  # that stop answering its heartbeat while the machine is overloaded
  "$STRIDE_ROUDI_BIN" -c "$STRIDE_ROUDI_CONFIG" -l info -m off </dev/null >>"$log_file" 2>&1 &
  pid=$!
  deadline=$((SECONDS + STRIDE_ROUDI_START_TIMEOUT_S))
  until grep -q "RouDi is ready for clients" "$log_file" 2>/dev/null; do
    if ! stride_is_running "$pid"; then
      wait "$pid" 2>/dev/null
      echo "iox-roudi exited before it was ready (see $log_file)" >&2
      return 1
    fi
    if ((SECONDS >= deadline)); then
      kill -KILL "$pid" 2>/dev/null
      wait "$pid" 2>/dev/null
      echo "iox-roudi was not ready within ${STRIDE_ROUDI_START_TIMEOUT_S} s (see $log_file)" >&2
      return 1
    fi
    sleep 0.05
  done
  STRIDE_ROUDI_PID="$pid"
  return 0
}

stride_roudi_stop() {
  local pid="$STRIDE_ROUDI_PID" waited=0
  [[ -n "$pid" ]] || return 0
  kill -TERM "$pid" 2>/dev/null
  # RouDi tells its remaining clients to go, then unmaps; a few seconds at most
  while stride_is_running "$pid" && ((waited < 100)); do
    sleep 0.05
    waited=$((waited + 1))
  done
  if stride_is_running "$pid"; then kill -KILL "$pid" 2>/dev/null; fi
  wait "$pid" 2>/dev/null
  STRIDE_ROUDI_PID=""
  return 0
}
