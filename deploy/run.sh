#!/usr/bin/env bash
# The README's main job: install what is missing, build, and launch the services that are ready.
#
#   bash deploy/run.sh [launch.sh options, e.g. --duration 10 --dds cyclone --hosts]
#
# Services are added by name to STACK below, in start order. When the plant (the loop's clock) is
# built, run.sh launches it with every other service of the stack that is built; until then it runs
# the bus demo (a stand-in plant publishing RobotState at 200 Hz and a listener that reports rate
# and latency). STRIDE_SERVICES=a,b overrides the choice. Every service gets --scenario
# (DEFAULT_SCENARIO below, or STRIDE_SCENARIO). Stop with Ctrl-C; logs go to logs/run-<time>/
# (or --logs DIR).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${STRIDE_BUILD_DIR:-$root/build}"

# The closed loop, plant first. A service joins by adding its name (binary build/bin/stride-NAME).
# The MPC (stride-mpc) is built and publishes plans, but the full-body walking integration (swing
# trajectories and touchdown handling between MPC and whole-body controller on the ODE humanoid) is
# not done yet, so the main job is the standing loop: plant + whole-body controller. Run the MPC
# beside it with STRIDE_SERVICES=plant,mpc,wbc at your own risk.
STACK=(plant wbc)
# What runs while the plant is not built yet.
DEMO=(demo-talker demo-listener)
# The scenario of the main job (the plant needs one): deploy/scenarios/default.yaml (the plant
# owner's choice); STRIDE_SCENARIO or --scenario override it.
DEFAULT_SCENARIO="$root/deploy/scenarios/default.yaml"

"$root/deploy/install-deps.sh"
"$root/deploy/build.sh"

services="${STRIDE_SERVICES:-}"
if [[ -z "$services" ]]; then
  ready=()
  for name in "${STACK[@]}"; do
    [[ -x "$build/bin/stride-$name" ]] && ready+=("$name")
  done
  if [[ -x "$build/bin/stride-plant" ]]; then
    services="$(IFS=,; echo "${ready[*]}")"
  else
    echo "run: the plant is not built yet (ready: ${ready[*]:-none}); running the bus demo" >&2
    services="$(IFS=,; echo "${DEMO[*]}")"
  fi
fi

args=(--services "$services" --bin "$build/bin")
case " $* " in
  *" --logs "*) ;;
  *) args+=(--logs "$root/logs/run-$(date +%Y%m%d-%H%M%S)") ;;
esac
# the scenario, unless the caller names one
scenario="${STRIDE_SCENARIO:-$DEFAULT_SCENARIO}"
if [[ " $* " != *" --scenario "* && -f "$scenario" ]]; then
  args+=(--scenario "$scenario")
fi
log_dir=""
prev=""
for a in "${args[@]}" "$@"; do
  [[ "$prev" == "--logs" ]] && log_dir="$a"
  prev="$a"
done
status=0
"$root/deploy/launch.sh" "${args[@]}" "$@" || status=$?
# the run's JSON summary, as the plant wrote it (its log names the file)
summary="$(sed -n 's/.*, summary \(.*\.json\).*/\1/p' "$log_dir/plant.log" 2>/dev/null | tail -n 1)"
if [[ -n "$summary" && -f "$summary" ]]; then
  echo "run: summary $summary"
  cat "$summary"
  echo
fi
exit "$status"
