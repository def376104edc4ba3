#!/usr/bin/env bash
# The README's main job: install what is missing, build, and walk: stride-plant, stride-mpc and
# stride-wbc as three processes over DDS in lockstep, standing, then 0.4 m/s on flat ground for
# 10 s (deploy/scenarios/walk_main.yaml). Then it prints the run's summary and plots the run to
# PNG (stride-plot), and prints where the files are.
#
#   bash deploy/run.sh [launch.sh options, e.g. --dds cyclone,plant=fast or --hosts]
#
# STRIDE_SERVICES=a,b overrides the services, STRIDE_SCENARIO (or --scenario) the scenario. Stop
# with Ctrl-C; logs go to logs/run-<time>/ (or --logs DIR).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${STRIDE_BUILD_DIR:-$root/build}"
STACK="plant,mpc,wbc"
DEFAULT_SCENARIO="$root/deploy/scenarios/walk_main.yaml"

"$root/deploy/install-deps.sh"
"$root/deploy/build.sh"

services="${STRIDE_SERVICES:-$STACK}"
args=(--services "$services" --bin "$build/bin")
case " $* " in
  *" --logs "*) ;;
  *) args+=(--logs "$root/logs/run-$(date +%Y%m%d-%H%M%S)") ;;
esac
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
  run_dir="$(dirname "$summary")"
  if [[ -x "$build/bin/stride-plot" ]]; then
    "$build/bin/stride-plot" "$run_dir" || echo "run: stride-plot failed (status $?)" >&2
  fi
  if [[ -x "$build/bin/stride-view" ]]; then
    echo "run: replay the run in a browser with: $build/bin/stride-view $run_dir"
  fi
fi
exit "$status"
