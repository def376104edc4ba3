#!/usr/bin/env bash
# Runs a deploy/launch.sh command that uses emulated hosts (--hosts/--place) and captures, with
# tcpdump in the hosts' switch namespace (stride-<launcher pid>-sw, docs/deploy.md "Emulated
# hosts"), the UDP packets one host sends, into PCAP:
#   capture_host.sh PCAP SOURCE_ADDRESS LAUNCH_COMMAND...
# The exit status is the launcher's. Without tcpdump, or when the switch namespace does not appear,
# it only runs the launcher and writes no PCAP (PCAP.log says why).
set -u
pcap="${1:?usage: capture_host.sh PCAP SOURCE_ADDRESS LAUNCH_COMMAND...}"
source_address="${2:?usage: capture_host.sh PCAP SOURCE_ADDRESS LAUNCH_COMMAND...}"
shift 2
rm -f "$pcap"
"$@" &
launcher=$!
switch_ns="stride-$launcher-sw"
capture=""
if ! command -v tcpdump >/dev/null 2>&1; then
  echo "tcpdump is missing (Debian package tcpdump): no capture" >"$pcap.log"
else
  for _ in $(seq 400); do
    ip netns list 2>/dev/null | grep -q "^$switch_ns\b" && break
    kill -0 "$launcher" 2>/dev/null || break
    sleep 0.025
  done
  if ip netns list 2>/dev/null | grep -q "^$switch_ns\b"; then
    # every port of the switch (the sender's veth, the bridge, the receivers' veths): a packet is
    # seen once per interface it crosses
    ip netns exec "$switch_ns" tcpdump -i any -U -n -w "$pcap" "udp and src host $source_address" \
      2>"$pcap.log" &
    capture=$!
  else
    echo "the switch namespace $switch_ns did not appear: no capture" >"$pcap.log"
  fi
fi
wait "$launcher"
status=$?
if [[ -n "$capture" ]]; then
  kill -INT "$capture" 2>/dev/null
  wait "$capture" 2>/dev/null
fi
exit "$status"
