#!/usr/bin/env bash
# Integration test: a RobotState stream crosses two emulated hosts (network namespaces joined by
# veth pairs on a bridge, unicast-only DDS profiles), each host running another DDS vendor, in both
# directions. Runs deploy/launch.sh --hosts end to end; the listener exits 0 after 200 in-order
# samples, which makes the launcher stop the talker and exit 0.
# Data can only have crossed the emulated network: the hosts are separate network namespaces and
# the generated profiles use UDP on the host's eth0 address only (no shared memory).
# Exits 77 (ctest SKIP_RETURN_CODE) with the reason when namespaces cannot be created.
#   netns_interop.sh BIN_DIR DOMAIN
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin_dir="$1" domain="$2"
export STRIDE_LOG_TAG="netns_interop"
# shellcheck source=deploy/lib/common.sh
source "$root/deploy/lib/common.sh"
# shellcheck source=deploy/lib/netns.sh
source "$root/deploy/lib/netns.sh"
# shellcheck source=deploy/lib/profiles.sh
source "$root/deploy/lib/profiles.sh"

if ! reason="$(stride_hosts_check)"; then
  echo "SKIPPED: network namespaces are not available here: $reason"
  exit 77
fi

logs="$(mktemp -d "${TMPDIR:-/tmp}/stride-netns.XXXXXX")"
trap 'stride_hosts_destroy; rm -rf "$logs"' EXIT
failures=0
for pair in fast:cyclone cyclone:fast; do
  talker="${pair%%:*}" listener="${pair#*:}"
  echo "== RobotState from host a ($talker) to host b ($listener), domain $domain"
  "$root/deploy/launch.sh" --bin "$bin_dir" --domain "$domain" --logs "$logs/$pair" \
    --services demo-talker,demo-listener --place demo-talker=a,demo-listener=b \
    --dds "demo-talker=$talker,demo-listener=$listener" \
    --arg demo-listener=--expect --arg demo-listener=200 \
    --arg demo-listener=--timeout --arg demo-listener=10 --grace 2
  status=$?
  sed 's/^/  talker| /' "$logs/$pair/demo-talker.log"
  sed 's/^/  listener| /' "$logs/$pair/demo-listener.log"
  if ((status != 0)) || ! grep -q "samples in order: done" "$logs/$pair/demo-listener.log"; then
    echo "FAIL: $talker -> $listener across namespaces (launch exit $status)"
    failures=$((failures + 1))
  else
    echo "PASS: $talker -> $listener across namespaces"
  fi
done
# Conformance cases across the emulated hosts, with the generated profiles: every field intact, and
# a deleted writer unmatched (the case that needs Cyclone's GenerateKeyhash with Fast DDS readers).
if stride_hosts_create "stride-$$-" a b 2>"$logs/hosts.err"; then
  for host in a b; do
    stride_write_host_profiles "$logs/hosts/$host" "${STRIDE_HOST_ADDR[$host]}" \
      "${STRIDE_HOST_ADDR[a]}" "${STRIDE_HOST_ADDR[b]}"
  done
  for case_name in fields unmatch; do
    for pair in fast:cyclone cyclone:fast; do
      pub="${pair%%:*}" sub="${pair#*:}"
      mapfile -t env_a < <(stride_host_env "$logs/hosts/a")
      mapfile -t env_b < <(stride_host_env "$logs/hosts/b")
      ip netns exec "${STRIDE_HOST_NS[b]}" env "${env_b[@]}" "$bin_dir/stride-conformance-app" \
        --dds "$sub" --role sub --case "$case_name" --domain "$domain" --timeout-ms 10000 \
        >"$logs/sub.log" 2>&1 &
      sub_pid=$!
      ip netns exec "${STRIDE_HOST_NS[a]}" env "${env_a[@]}" "$bin_dir/stride-conformance-app" \
        --dds "$pub" --role pub --case "$case_name" --domain "$domain" --timeout-ms 10000 \
        >"$logs/pub.log" 2>&1 &
      pub_pid=$!
      wait "$pub_pid"; pub_status=$?
      wait "$sub_pid"; sub_status=$?
      sed 's/^/  pub| /' "$logs/pub.log"
      sed 's/^/  sub| /' "$logs/sub.log"
      if ((pub_status == 0 && sub_status == 0)); then
        echo "PASS: conformance case $case_name, $pub (host a) -> $sub (host b)"
      else
        echo "FAIL: conformance case $case_name, $pub (host a) -> $sub (host b)"
        failures=$((failures + 1))
      fi
    done
  done
  stride_hosts_destroy
else
  echo "FAIL: could not create the emulated hosts: $(cat "$logs/hosts.err")"
  failures=$((failures + 1))
fi

# the launcher must have removed its namespaces
if ip netns list | grep -q "^stride-"; then
  leftover="$(ip netns list | grep '^stride-' | cut -d' ' -f1 | paste -sd' ')"
  # only ours count: launchers of this test are gone, so any stride-<pid>- with a dead pid is ours
  for ns in $leftover; do
    pid="${ns#stride-}" pid="${pid%%-*}"
    # launcher namespaces are stride-<pid>-<host>; others (a developer's stride-<name>) are not ours
    [[ "$pid" =~ ^[0-9]+$ ]] || continue
    if ! kill -0 "$pid" 2>/dev/null; then
      echo "FAIL: namespace $ns left behind"
      failures=$((failures + 1))
    fi
  done
fi
exit $((failures > 0))
