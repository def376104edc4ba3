#!/usr/bin/env bash
# ctest fixture of the shared-memory tests: starts the iceoryx RouDi that Cyclone DDS's shared
# memory needs (deploy/lib/shm.sh), or uses one that already runs, and stops what it started.
#   roudi_fixture.sh start STATE_DIR     writes STATE_DIR/roudi.pid ("" when the RouDi is not ours)
#   roudi_fixture.sh stop STATE_DIR
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
STRIDE_LOG_TAG="roudi-fixture"
source "$here/../../../deploy/lib/common.sh"
source "$here/../../../deploy/lib/shm.sh"
action="$1" state="$2"
mkdir -p "$state"
case "$action" in
  start)
    : >"$state/roudi.log"
    if ! stride_roudi_start "$state/roudi.log"; then
      tail -n 20 "$state/roudi.log"
      exit 1
    fi
    printf '%s\n' "$STRIDE_ROUDI_PID" >"$state/roudi.pid"
    if [[ -n "$STRIDE_ROUDI_PID" ]]; then
      echo "started iox-roudi (pid $STRIDE_ROUDI_PID)"
    else
      echo "an iceoryx RouDi already runs on this machine: using it"
    fi
    ;;
  stop)
    STRIDE_ROUDI_PID="$(cat "$state/roudi.pid" 2>/dev/null || true)"
    if [[ -n "$STRIDE_ROUDI_PID" ]] && [[ "$(cat "/proc/$STRIDE_ROUDI_PID/comm" 2>/dev/null)" == iox-roudi ]]; then
      stride_roudi_stop
      echo "stopped iox-roudi"
    fi
    rm -f "$state/roudi.pid"
    ;;
  *) echo "usage: roudi_fixture.sh start|stop STATE_DIR" >&2; exit 2 ;;
esac
exit 0
