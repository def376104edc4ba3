#!/usr/bin/env bash
# docs/deploy.md's two-machine recipe, checked on two emulated machines: two network namespaces,
# each running deploy/launch.sh --peers A,B --address OWN with its share of the stack (plant and
# whole-body controller on A, the MPC on B), each behind the nftables rules the doc gives (input
# policy drop; loopback, established and UDP from the peer to the RTPS unicast ports of the domain
# accepted). With the rules the MPC plans from A's states; without the port rule it gets nothing,
# which shows that the doc's port range is the one that matters.
#   usage: test_peers_firewall.sh BIN_DIR DOMAIN     exit 77 (skip) without namespaces or nft
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="$(cd "${1:?usage: test_peers_firewall.sh BIN_DIR DOMAIN}" && pwd)"
domain="${2:?usage: test_peers_firewall.sh BIN_DIR DOMAIN}"
STRIDE_LOG_TAG="test_peers_firewall"
# shellcheck source=deploy/lib/common.sh
source "$root/deploy/lib/common.sh"
# shellcheck source=deploy/lib/netns.sh
source "$root/deploy/lib/netns.sh"
if ! reason="$(stride_hosts_check)"; then
  echo "SKIP: cannot create network namespaces: $reason"
  exit 77
fi
if ! command -v nft >/dev/null 2>&1; then
  echo "SKIP: nft (Debian package nftables) is not installed"
  exit 77
fi
work="$(mktemp -d "${TMPDIR:-/tmp}/stride-peers-fw.XXXXXX")"
trap 'stride_hosts_destroy; rm -rf "$work"' EXIT
stride_hosts_create "stride-$$-" a b || { echo "FAIL - cannot create the hosts"; exit 1; }
A="${STRIDE_HOST_ADDR[a]}" B="${STRIDE_HOST_ADDR[b]}"
# RTPS ports (both vendors' default mapping): 7400 + 250 d + 10 + 2 i (discovery) and + 11 + 2 i
# (data), participant index i = 0 .. 11 on each host (the generated profiles probe 12)
first=$((7400 + 250 * domain + 10)) last=$((7400 + 250 * domain + 11 + 2 * 11))

firewall() { # firewall HOST PEER_ADDRESS with|without
  local rule=""
  [[ "$3" == with ]] && rule="ip saddr $2 udp dport $first-$last accept"
  ip netns exec "${STRIDE_HOST_NS[$1]}" nft -f - <<EOF
flush ruleset
table inet stride_fw {
  chain input {
    type filter hook input priority filter; policy drop;
    iif "lo" accept
    ct state established,related accept
    $rule
  }
}
EOF
}

failures=0
check() {
  if [[ "$2" == 0 ]]; then echo "ok   - $1"; else echo "FAIL - $1"; failures=$((failures + 1)); fi
}

run() { # run with|without -> prints the MPC's plans out
  local logs="$work/$1"
  if ! firewall a "$B" "$1" || ! firewall b "$A" "$1"; then
    echo "nft failed" >&2
    return 1
  fi
  ip netns exec "${STRIDE_HOST_NS[b]}" "$root/deploy/launch.sh" --bin "$bin" --services mpc --dds cyclone \
    --domain "$domain" --peers "$A,$B" --address "$B" --logs "$logs/b" --duration 12 --grace 3 \
    >"$logs.b.out" 2>&1 &
  local mpc_launcher=$!
  ip netns exec "${STRIDE_HOST_NS[a]}" "$root/deploy/launch.sh" --bin "$bin" --services plant,wbc --dds fast \
    --domain "$domain" --peers "$A,$B" --address "$A" --logs "$logs/a" \
    --scenario "$root/deploy/scenarios/default.yaml" --arg plant=--duration=4 --arg plant=--ack-from=mpc \
    --grace 3 >"$logs.a.out" 2>&1
  local a_status=$?
  kill -TERM "$mpc_launcher" 2>/dev/null
  wait "$mpc_launcher"
  local plans
  plans="$(sed -n 's/.*stride-mpc: stopped: .* \([0-9]*\) plans out.*/\1/p' "$logs/b/mpc.log" | tail -1)"
  echo "${a_status} ${plans:-0}"
}

read -r a_status plans < <(run with)
check "with the doc's rules (udp $first-$last from the peer) the plant's side runs (exit $a_status)" "$a_status"
check "and the MPC on the other machine plans from its states ($plans plans)" $((plans < 20))
read -r a_status plans < <(run without)
check "without the port rule the MPC gets nothing ($plans plans)" $((plans != 0))
exit $((failures > 0))
