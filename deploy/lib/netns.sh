# shellcheck shell=bash
# Emulated hosts for multi-host runs on one machine: each "host" is a Linux network namespace with
# one interface, eth0, on a private test network. The hosts' eth0 are veth pairs whose other ends
# sit on a bridge in a separate "switch" namespace, so traffic between hosts crosses real network
# interfaces and never touches the machine's own network namespace or any outside network.
#
# Addresses come from 198.18.0.0/15, the range reserved for network benchmarking (RFC 2544):
# host i (0-based) gets 198.18.0.(10 + i)/24.
#
#   stride_hosts_check                          fails with a reason when namespaces can't be made
#   stride_hosts_create PREFIX NAME...          creates the switch and one namespace per host name
#   stride_hosts_destroy                        deletes everything stride_hosts_create made
#   stride_hosts_cleanup_stale                  deletes namespaces left by launchers that died
#
# After stride_hosts_create: STRIDE_HOST_NS[name] is the namespace, STRIDE_HOST_ADDR[name] the
# address, STRIDE_HOST_ORDER the names in creation order.

STRIDE_HOST_SUBNET="${STRIDE_HOST_SUBNET:-198.18.0}"
declare -gA STRIDE_HOST_NS=()
# shellcheck disable=SC2034 # read by the sourcing script
declare -gA STRIDE_HOST_ADDR=()
declare -ga STRIDE_HOST_ORDER=()
declare -ga STRIDE_NETNS_CREATED=()

# Prints why network namespaces cannot be created here and returns 1; returns 0 when they can.
stride_hosts_check() {
  if ! command -v ip >/dev/null 2>&1; then
    echo "the 'ip' command (iproute2) is missing"
    return 1
  fi
  if [[ "$(id -u)" -ne 0 ]]; then
    echo "creating network namespaces needs root (CAP_NET_ADMIN and CAP_SYS_ADMIN); running as uid $(id -u)"
    return 1
  fi
  local probe="stride-probe-$$-$RANDOM" err
  if ! err="$(ip netns add "$probe" 2>&1)"; then
    echo "cannot create a network namespace: ${err}"
    return 1
  fi
  if ! err="$(ip -n "$probe" link add stride-probe type veth peer name stride-probe2 2>&1)"; then
    ip netns del "$probe" 2>/dev/null
    echo "cannot create a veth pair in a network namespace: ${err}"
    return 1
  fi
  ip netns del "$probe" 2>/dev/null
  return 0
}

stride__netns_add() {
  local ns="$1"
  ip netns add "$ns" || return 1
  STRIDE_NETNS_CREATED+=("$ns")
  ip -n "$ns" link set lo up
}

stride_hosts_create() {
  local prefix="$1"
  shift
  local switch_ns="${prefix}sw" index=0 name ns address port
  stride__netns_add "$switch_ns" || return 1
  ip -n "$switch_ns" link add br0 type bridge || return 1
  ip -n "$switch_ns" link set br0 up || return 1
  for name in "$@"; do
    ns="${prefix}${name}"
    address="${STRIDE_HOST_SUBNET}.$((10 + index))"
    port="p${index}"
    stride__netns_add "$ns" || return 1
    # created in the switch namespace, the peer end moves straight into the host as eth0
    ip -n "$switch_ns" link add "$port" type veth peer name eth0 netns "$ns" || return 1
    ip -n "$switch_ns" link set "$port" master br0 || return 1
    ip -n "$switch_ns" link set "$port" up || return 1
    ip -n "$ns" addr add "${address}/24" dev eth0 || return 1
    ip -n "$ns" link set eth0 up || return 1
    STRIDE_HOST_NS["$name"]="$ns"
    # shellcheck disable=SC2034 # read by the sourcing script
    STRIDE_HOST_ADDR["$name"]="$address"
    STRIDE_HOST_ORDER+=("$name")
    index=$((index + 1))
  done
  stride__hosts_wait_links
}

# veth links take a moment to come up (carrier, bridge port state); wait until every host's eth0
# and every switch port reports state UP before any service starts, so discovery does not race the
# link. (ping is not a dependency, so the check reads link states.)
stride__hosts_wait_links() {
  local ns port deadline=$((SECONDS + 5))
  local switch_ns="${STRIDE_NETNS_CREATED[0]}"
  for ns in "${STRIDE_HOST_NS[@]}"; do
    until ip -n "$ns" -o link show eth0 2>/dev/null | grep -q 'state UP'; do
      if ((SECONDS > deadline)); then
        echo "eth0 of namespace '$ns' did not come up" >&2
        return 1
      fi
      sleep 0.05
    done
  done
  for ((port = 0; port < ${#STRIDE_HOST_ORDER[@]}; port++)); do
    until ip -n "$switch_ns" -o link show "p${port}" 2>/dev/null | grep -q 'state UP'; do
      if ((SECONDS > deadline)); then
        echo "switch port p${port} did not come up" >&2
        return 1
      fi
      sleep 0.05
    done
  done
  return 0
}

stride_hosts_destroy() {
  local i
  for ((i = ${#STRIDE_NETNS_CREATED[@]} - 1; i >= 0; i--)); do
    ip netns del "${STRIDE_NETNS_CREATED[$i]}" 2>/dev/null || true
  done
  STRIDE_NETNS_CREATED=()
}

# Namespaces are named stride-<launcher pid>-<host>; delete those whose launcher is gone (it was
# killed with SIGKILL, say, and could not clean up).
stride_hosts_cleanup_stale() {
  local ns pid removed=0
  while read -r ns _; do
    if [[ "$ns" =~ ^stride-([0-9]+)- ]]; then
      pid="${BASH_REMATCH[1]}"
      if ! kill -0 "$pid" 2>/dev/null; then
        ip netns del "$ns" && removed=$((removed + 1))
      fi
    fi
  done < <(ip netns list 2>/dev/null)
  echo "$removed"
}
