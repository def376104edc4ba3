#!/usr/bin/env bash
# The standing stack with the MPC on another emulated host: deploy/launch.sh --place plant=a,wbc=a,mpc=b
# (network namespaces, unicast-only generated profiles), per vendor pair and mode. A run passes when
# the launcher exits 0, the plant's run did not end on a lockstep timeout, the MPC planned from
# RobotStates that crossed the link (at least 50 plans out), and a probe on host a (stride-topic echo
# in the host's namespace, with the host's profiles and the controller's vendor) received at least
# 20 of those plans across the link in 3 s. Whether the robot stays up is printed but not judged: the
# MPC's plans beside a standing controller are not the walking integration, and the same stack falls
# now and then on one host too.
#   usage: test_hosts_stack.sh BIN_DIR DOMAIN [--all]
#   default: plant/wbc on Fast DDS with the MPC on Cyclone DDS in lockstep, and the reverse in
#   realtime; --all: the four vendor pairs in both modes. Exit 77 (skip) without namespaces.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="$(cd "${1:?usage: test_hosts_stack.sh BIN_DIR DOMAIN [--all]}" && pwd)"
domain="${2:?usage: test_hosts_stack.sh BIN_DIR DOMAIN [--all]}"
all="${3:-}"
STRIDE_LOG_TAG="test_hosts_stack"
# shellcheck source=deploy/lib/common.sh
source "$root/deploy/lib/common.sh"
# shellcheck source=deploy/lib/netns.sh
source "$root/deploy/lib/netns.sh"
if ! reason="$(stride_hosts_check)"; then
  echo "SKIP: cannot create network namespaces: $reason"
  exit 77
fi
for b in stride-plant stride-wbc stride-mpc stride-topic; do
  [[ -x "$bin/$b" ]] || { echo "FAIL - $b is not built in $bin"; exit 1; }
done
work="$(mktemp -d "${TMPDIR:-/tmp}/stride-hosts-stack.XXXXXX")"
trap 'rm -rf "$work"' EXIT

declare -a cases=("fast cyclone lockstep" "cyclone fast realtime")
if [[ "$all" == "--all" ]]; then
  cases=()
  for mode in lockstep realtime; do
    for a in fast cyclone; do
      for b in fast cyclone; do cases+=("$a $b $mode"); done
    done
  done
fi

failures=0
printf '%-12s %-8s %-9s %-4s %-24s %-6s %-9s %-11s %-12s %s\n' "a(plant,wbc)" "b(mpc)" mode exit "plant end" "fell" "plans out" "probe on a" "wbc non-state in" verdict
for c in "${cases[@]}"; do
  read -r va vb mode <<<"$c"
  logs="$work/$va-$vb-$mode"
  start=$SECONDS
  "$root/deploy/launch.sh" --bin "$bin" --services plant,wbc,mpc --place plant=a,wbc=a,mpc=b \
    --dds "plant=$va,wbc=$va,mpc=$vb" --domain "$domain" --logs "$logs" \
    --scenario "$root/deploy/scenarios/default.yaml" --arg plant=--duration=5 --arg "plant=--mode=$mode" \
    --grace 3 >"$logs.out" 2>&1 &
  launcher=$!
  probe=0
  for _ in $(seq 200); do grep -q "started mpc" "$logs/launch.log" 2>/dev/null && break; sleep 0.05; done
  if grep -q "started mpc" "$logs/launch.log" 2>/dev/null; then
    probe="$(ip netns exec "stride-$launcher-a" env STRIDE_FASTDDS_PROFILE="$logs/hosts/a/fastdds.xml" \
      STRIDE_CYCLONEDDS_PROFILE="$logs/hosts/a/cyclonedds.xml" \
      "$bin/stride-topic" echo stride/locomotion_plan --dds "$va" --domain "$domain" --duration 3 2>/dev/null |
      grep -c '"knot_count"')"
  fi
  wait "$launcher"
  status=$?
  summary="$(find "$logs" -maxdepth 1 -name '*_summary.json' | head -1)"
  end="$(grep -o '"end_reason": "[^"]*"' "$summary" 2>/dev/null | cut -d'"' -f4)"
  sim="$(grep -o '"sim_time_s": [0-9.]*' "$summary" 2>/dev/null | awk '{ print $2 }')"
  fell="$(grep -o '"fell": [a-z]*' "$summary" 2>/dev/null | awk '{ print $2 }')"
  plans="$(sed -n 's/.*stride-mpc: stopped: .* \([0-9]*\) plans out.*/\1/p' "$logs/mpc.log" | tail -1)"
  read -r wbc_in wbc_out < <(sed -n 's/.*stride-wbc: stopped: \([0-9]*\) in, \([0-9]*\) out.*/\1 \2/p' "$logs/wbc.log" | tail -1)
  received=$((${wbc_in:-0} - ${wbc_out:-0}))
  verdict=ok
  if ((status != 0)) || [[ -z "$end" || "$end" == timeout* ]] || ((${plans:-0} < 50)) || ((probe < 20)); then
    verdict=FAIL
    failures=$((failures + 1))
    tail -n 5 "$logs.out" "$logs"/*.log 2>/dev/null | sed 's/^/    /'
  fi
  printf '%-12s %-8s %-9s %-4s %-24s %-6s %-9s %-11s %-12s %s (%d s)\n' "$va" "$vb" "$mode" "$status" \
    "${end:-none} at $(printf '%.2f' "${sim:-0}") s" "${fell:-?}" "${plans:-0}" "$probe" "$received" "$verdict" \
    $((SECONDS - start))
done
((failures == 0)) && echo "ok   - the stack runs with the MPC on another host (${#cases[@]} cases)"
exit $((failures > 0))
