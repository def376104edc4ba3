#!/bin/bash
# Encryption on the wire: RobotState, JointCommand and LocomotionPlan samples with a known field
# pattern (stride-security-probe canary: every double of one array is 1234.5678 and source_id is
# "STRIDE-CANARY") cross the loopback of a network namespace this test makes, while tcpdump
# captures every UDP packet there. With security on, the samples arrive and neither pattern appears
# in the capture; with security off, the same run shows both (so the search can fail).
# Each pair of vendors (publisher:subscriber) is run; the identities are the stack's (plant
# publishes RobotState, wbc JointCommand, mpc LocomotionPlan), from one of two deployments whose
# identities are issued for opposite vendor placements (setup.sh --vendors), so that in a mixed
# pair the Cyclone participant starts the handshake (docs/security.md, "Mixing the vendors").
# Skips (exit 77) without root, network namespaces or tcpdump.
# usage: test_security_wire.sh BIN_DIR SOURCE_DIR
set -u
SEC_BIN="$1"
SEC_SRC="$2"
domain=84 # stride/bus/test_domains.hpp: kSecurity, wire capture
# shellcheck source=tests/security/lib.sh
source "$SEC_SRC/tests/security/lib.sh"
SEC_WORK="$(mktemp -d)"
ns="stride-secwire-$$"
cleanup() {
  ip netns del "$ns" 2>/dev/null
  sec_cleanup_work
}
trap cleanup EXIT

command -v tcpdump >/dev/null 2>&1 || { echo "SKIP: tcpdump is missing (Debian package tcpdump)"; exit 77; }
[[ "$(id -u)" == 0 ]] || { echo "SKIP: making a network namespace needs root (uid $(id -u))"; exit 77; }
if ! err="$(ip netns add "$ns" 2>&1)"; then echo "SKIP: cannot make a network namespace: $err"; exit 77; fi
ip -n "$ns" link set lo up

declare -A placement=([a]="plant=fast,wbc=cyclone,mpc=fast" [b]="plant=cyclone,wbc=fast,mpc=cyclone")
for d in a b; do
  "$SEC_SRC/deploy/security/setup.sh" --out "$SEC_WORK/$d" --bin "$SEC_BIN" --quiet \
    --identities plant,wbc,mpc --vendors "${placement[$d]}" || { echo "FAIL: setup.sh"; exit 1; }
done
# the deployment in which identity ID runs on VENDOR
deployment_for() { [[ ",${placement[a]}," == *",$1=$2,"* ]] && echo a || echo b; }
probe="$SEC_BIN/stride-security-probe"
in_ns() { ip netns exec "$ns" "$@"; }

# pattern counts in a pcap: the 8 bytes of 1234.5678 (little endian) three times in a row, and
# the source_id string
count_patterns() {
  python3 - "$1" <<'EOF'
import struct, sys
data = open(sys.argv[1], "rb").read()
canary = struct.pack("<d", 1234.5678) * 3
print(data.count(canary), data.count(b"STRIDE-CANARY"), len(data))
EOF
}

# run VENDOR_PUB VENDOR_SUB on|off
run() {
  local pub="$1" sub="$2" security="$3" tag="$1-$2-$3"
  local pcap="$SEC_WORK/$tag.pcap"
  local -a env_of=()
  # ip netns exec and timeout exec in place: $! is the process to stop (with SIGTERM: a background
  # job of a script ignores SIGINT)
  ip netns exec "$ns" timeout 60 tcpdump -i lo -U -n -w "$pcap" udp 2>"$SEC_WORK/$tag.tcpdump" &
  local dump=$!
  for _ in $(seq 100); do grep -q "listening on" "$SEC_WORK/$tag.tcpdump" && break; sleep 0.05; done
  local -a pids=()
  local topic pub_id sub_id i=0
  for topic in stride/robot_state:plant:wbc stride/joint_command:wbc:plant stride/locomotion_plan:mpc:wbc; do
    IFS=: read -r topic pub_id sub_id <<<"$topic"
    if [[ "$security" == on ]]; then
      env_of=(STRIDE_SECURITY_DIR="$SEC_WORK/$(deployment_for "$pub_id" "$pub")")
    else
      env_of=(-u STRIDE_SECURITY_DIR)
    fi
    in_ns env "${env_of[@]}" STRIDE_SECURITY_IDENTITY="$sub_id" timeout 30 "$probe" canary sub \
      --topic "$topic" --dds "$sub" --domain "$domain" --count 50 --timeout 15 \
      >"$SEC_WORK/$tag.sub$i" 2>&1 &
    pids+=($!)
    in_ns env "${env_of[@]}" STRIDE_SECURITY_IDENTITY="$pub_id" timeout 45 "$probe" canary pub \
      --topic "$topic" --dds "$pub" --domain "$domain" --count 50 --rate 200 --timeout 15 \
      >"$SEC_WORK/$tag.pub$i" 2>&1 &
    pids+=($!)
    i=$((i + 1))
  done
  for pid in "${pids[@]}"; do wait "$pid"; done
  kill -TERM "$dump" 2>/dev/null
  wait "$dump" 2>/dev/null
  local received=() r
  for i in 0 1 2; do
    r="$(sed -n 's/.*"received": \([0-9]*\).*/\1/p' "$SEC_WORK/$tag.sub$i")"
    received+=("${r:-0}")
  done
  read -r doubles strings bytes < <(count_patterns "$pcap")
  echo "  $pub -> $sub, security $security: received ${received[*]} canaries (RobotState, JointCommand, LocomotionPlan); capture $bytes bytes: double pattern $doubles times, 'STRIDE-CANARY' $strings times"
  for i in 0 1 2; do
    ((received[i] >= 50)) && ok ||
      fail "$tag: subscriber $i received ${received[i]} of 50 canaries: $(cat "$SEC_WORK/$tag.sub$i" "$SEC_WORK/$tag.pub$i")"
  done
  if [[ "$security" == on ]]; then
    ((doubles == 0 && strings == 0)) && ok || fail "$tag: the pattern is in clear on the wire ($doubles, $strings times)"
  else
    # the open control only has to show the pattern in clear: the readers counted 150 samples, and
    # the capture itself drops packets under load (CI runs saw 147, and 116 strings with 446
    # doubles), so 50 (one topic's worth) is enough
    ((doubles >= 50 && strings >= 50)) && ok || fail "$tag: the open run shows the pattern only $doubles/$strings times"
  fi
}

for pair in fast:fast cyclone:cyclone fast:cyclone cyclone:fast; do
  for security in off on; do
    run "${pair%%:*}" "${pair##*:}" "$security"
  done
done
sec_finish
