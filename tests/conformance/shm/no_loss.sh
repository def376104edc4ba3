#!/usr/bin/env bash
# No loss across processes with shared memory on (docs/conformance.md, "Shared memory"):
#   no_loss.sh BIN_DIR DOMAIN PUB_VENDOR SUB_VENDOR [COUNT]
# Runs stride-shm-stream's subscriber and publisher as two processes in a network namespace of
# its own, with deploy/profiles/*_shm.xml for both vendors: COUNT RobotState and COUNT
# JointCommand samples at 1 kHz on the table's reliable topics must all arrive, once each, in
# order. The namespace's UDP counter tells which path the data took: for a same-vendor pair it must
# be shared memory (below 0.6 UDP datagrams per sample; over UDP each sample is at least one). A
# Fast DDS <-> Cyclone pair falls back to UDP and must lose nothing either. The iceoryx RouDi comes
# from the ctest fixture (roudi_fixture.sh). Without namespaces: exit 77 (skipped), with the reason.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$here/../../.."
STRIDE_LOG_TAG="shm-no-loss"
source "$root/deploy/lib/common.sh"
source "$root/deploy/lib/netns.sh"
source "$root/deploy/lib/shm.sh"
bin="$1" domain="$2" pub="$3" sub="$4" count="${5:-5000}"

if ! reason="$(stride_hosts_check)"; then
  echo "SKIPPED: $reason"
  exit 77
fi
ns="stride-shmloss-$$"
out="$(mktemp -d "${TMPDIR:-/tmp}/stride-shm-no-loss.XXXXXX")"
cleanup() {
  ip netns del "$ns" 2>/dev/null
  rm -rf "$out"
}
trap cleanup EXIT
ip netns add "$ns" && ip -n "$ns" link set lo up || { echo "FAIL: cannot create namespace $ns"; exit 1; }

stride_shm_parse both
mapfile -t shm_env < <(stride_shm_env "${STRIDE_PROFILE_DIR:-$root/deploy/profiles}")
udp_out() { ip netns exec "$ns" awk '/^Udp:/ { n++; if (n == 2) print $5 }' /proc/net/snmp; }

before="$(udp_out)"
ip netns exec "$ns" env "${shm_env[@]}" "$bin/stride-shm-stream" --role sub --dds "$sub" \
  --domain "$domain" --count "$count" --timeout-s 40 >"$out/sub.log" 2>&1 &
sub_pid=$!
for _ in $(seq 200); do grep -q "sub: ready" "$out/sub.log" && break; sleep 0.05; done
ip netns exec "$ns" env "${shm_env[@]}" "$bin/stride-shm-stream" --role pub --dds "$pub" \
  --domain "$domain" --count "$count" --timeout-s 40 >"$out/pub.log" 2>&1 &
pub_pid=$!
wait "$sub_pid"; sub_status=$?
wait "$pub_pid"; pub_status=$?
after="$(udp_out)"

echo "== no loss with shared memory: $pub -> $sub, domain $domain, $count samples per topic"
sed 's/^/pub| /' "$out/pub.log"
sed 's/^/sub| /' "$out/sub.log"
per_sample="$(awk -v d="$((after - before))" -v n="$((2 * count))" 'BEGIN { printf "%.3f", d / n }')"
echo "UDP datagrams sent in the namespace: $((after - before)) for $((2 * count)) samples ($per_sample per sample)"
status=0
((pub_status == 0 && sub_status == 0)) || { echo "FAIL: publisher exit $pub_status, subscriber exit $sub_status"; status=1; }
if [[ "$pub" == "$sub" ]] && ! awk -v x="$per_sample" 'BEGIN { exit !(x < 0.6) }'; then
  echo "FAIL: $per_sample UDP datagrams per sample: the data did not go through shared memory"
  status=1
fi
((status == 0)) && echo "PASSED"
exit "$status"
