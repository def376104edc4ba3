#!/usr/bin/env bash
# Starts a named set of stride services as separate processes and supervises them.
#
#   deploy/launch.sh --services plant,wbc --dds plant=fast,wbc=cyclone --domain 7 --logs DIR
#
# Each service is the binary BIN/stride-<name>. It is started as
#   stride-<name> --dds <vendor> --domain <id> [--scenario FILE] [extra args]
# with STRIDE_DDS, STRIDE_DOMAIN, STRIDE_SERVICE, STRIDE_LOG_DIR (and STRIDE_SCENARIO) in its
# environment, and its stdout and stderr go to DIR/<name>.log. The launcher stops every service
# (SIGTERM, then SIGKILL after a grace period), by process id, on Ctrl-C / SIGTERM, after
# --duration, or as soon as any one service exits. Its exit status is 0 after a requested stop in
# which every service exited cleanly, else the status of the first service that failed.
#
# With --hosts each service runs on an emulated host: a network namespace with its own address on
# a private test network (see deploy/lib/netns.sh) and generated unicast-only DDS profiles; the
# namespaces are removed afterwards, also on failure. With --shm the services of this host use
# shared memory (Fast DDS's SHM transport, Cyclone's iceoryx, whose RouDi daemon the launcher starts
# and stops; deploy/lib/shm.sh). See docs/deploy.md.
set -uo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
STRIDE_LOG_TAG="launch"
# shellcheck source=deploy/lib/common.sh
source "$here/lib/common.sh"
# shellcheck source=deploy/lib/profiles.sh
source "$here/lib/profiles.sh"
# shellcheck source=deploy/lib/netns.sh
source "$here/lib/netns.sh"
# shellcheck source=deploy/lib/supervise.sh
source "$here/lib/supervise.sh"
# shellcheck source=deploy/lib/shm.sh
source "$here/lib/shm.sh"
# shellcheck source=deploy/lib/security.sh
source "$here/lib/security.sh"

usage() {
  cat <<'EOF'
Usage: deploy/launch.sh --services NAME[,NAME...] [options] [-- ARG...]

  --services LIST     services to start; NAME runs BIN/stride-NAME
  --dds SPEC          DDS vendor: one for all ("cyclone"), per service ("plant=fast,wbc=cyclone"),
                      or both ("cyclone,plant=fast"). Vendors: fast, cyclone. Default: $STRIDE_DDS
                      or fast
  --domain ID         DDS domain id, 0..232 (default: $STRIDE_DOMAIN or 0)
  --logs DIR          log folder, one NAME.log per service (default: logs/launch-<time>)
  --scenario FILE     scenario file, passed to every service as --scenario FILE
  --hosts             run every service on its own emulated host (network namespace)
  --place SPEC        hosts per service, e.g. "plant=a,wbc=a,mpc=b" (implies --hosts)
  --peers LIST        real multi-host run: comma-separated addresses of all hosts (this one
  --address ADDR        included) and this host's address; generates unicast-only profiles
  --shm WHICH         shared memory between this host's services: off, fast, cyclone or both
                      (default: $STRIDE_SHM or off); cyclone starts an iceoryx RouDi if none runs
  --secure            DDS Security: authentication, signed permissions, encryption (a test CA
                      in LOGS/security unless --security-dir; with --peers, give --security-dir)
  --security-dir DIR  identities made by deploy/security/setup.sh (implies --secure)
  --insecure          an open domain even with $STRIDE_SECURITY_DIR set (and no --peers warning)
  --arg NAME=ARG      one extra argument for service NAME (repeat for more)
  --bin DIR           folder of the service binaries (default: $STRIDE_BIN_DIR or build/bin)
  --duration SECONDS  stop everything after this long (default: run until Ctrl-C)
  --restart SPEC      restart policy per service: "mpc=on-failure,wbc=always:3" (no, on-failure,
                      always; ":N" restarts in a row at most, default 5; a bare POLICY is the
                      default). Default: no service is restarted
  --restart-backoff S[:MAX]  delay before a restart, doubled in a row, at most MAX (0.5:8)
  --faults TEXT       link faults, one topic per option, e.g.
                      'stride/locomotion_plan: {delay_ms: 20, loss: 0.1}' (docs/bus.md)
  --grace SECONDS     time between SIGTERM and SIGKILL when stopping (default: 5)
  --dry-run           check everything and print the commands, start nothing
  --cleanup-stale     delete namespaces left behind by killed launchers, then exit
  -h, --help          this text
  -- ARG...           extra arguments for every service
EOF
}

# ---- arguments -------------------------------------------------------------------------------
services_csv=""
dds_spec="${STRIDE_DDS:-fast}"
domain="${STRIDE_DOMAIN:-0}"
log_dir=""
scenario=""
use_hosts=0
place_spec=""
peers_csv=""
own_address=""
shm_spec="${STRIDE_SHM:-off}"
bin_dir="${STRIDE_BIN_DIR:-$root/build/bin}"
duration=""
grace=5
dry_run=0
declare -a common_args=()
restart_spec=""
restart_backoff=""
faults_text=""
declare -a faults_list=()
declare -A extra_args=() # service -> NUL-separated list

need_value() { [[ $# -ge 2 && -n "$2" ]] || stride_die "option $1 needs a value (see --help)"; }

while [[ $# -gt 0 ]]; do
  case "$1" in
    --services) need_value "$@"; services_csv="$2"; shift 2 ;;
    --services=*) services_csv="${1#*=}"; shift ;;
    --dds) need_value "$@"; dds_spec="$2"; shift 2 ;;
    --dds=*) dds_spec="${1#*=}"; shift ;;
    --domain) need_value "$@"; domain="$2"; shift 2 ;;
    --domain=*) domain="${1#*=}"; shift ;;
    --logs) need_value "$@"; log_dir="$2"; shift 2 ;;
    --logs=*) log_dir="${1#*=}"; shift ;;
    --scenario) need_value "$@"; scenario="$2"; shift 2 ;;
    --scenario=*) scenario="${1#*=}"; shift ;;
    --hosts) use_hosts=1; shift ;;
    --place) need_value "$@"; place_spec="$2"; use_hosts=1; shift 2 ;;
    --place=*) place_spec="${1#*=}"; use_hosts=1; shift ;;
    --peers) need_value "$@"; peers_csv="$2"; shift 2 ;;
    --address) need_value "$@"; own_address="$2"; shift 2 ;;
    --shm) need_value "$@"; shm_spec="$2"; shift 2 ;;
    --shm=*) shm_spec="${1#*=}"; shift ;;
    --arg)
      need_value "$@"
      [[ "$2" == *=* ]] || stride_die "--arg '$2': expected NAME=ARG"
      extra_args["${2%%=*}"]+="${2#*=}"$'\x1f'
      shift 2
      ;;
    --bin) need_value "$@"; bin_dir="$2"; shift 2 ;;
    --duration) need_value "$@"; duration="$2"; shift 2 ;;
    --grace) need_value "$@"; grace="$2"; shift 2 ;;
    --restart) need_value "$@"; restart_spec="$2"; shift 2 ;;
    --restart=*) restart_spec="${1#*=}"; shift ;;
    --restart-backoff) need_value "$@"; restart_backoff="$2"; shift 2 ;;
    --faults) need_value "$@"; faults_list+=("$2"); faults_text+="$2"$'\n'; shift 2 ;;
    --dry-run) dry_run=1; shift ;;
    --cleanup-stale)
      command -v ip >/dev/null 2>&1 || stride_die "the 'ip' command (iproute2) is missing"
      stride_log "removed $(stride_hosts_cleanup_stale) stale namespace(s)"
      exit 0
      ;;
    -h | --help) usage; exit 0 ;;
    --) shift; common_args=("$@"); break ;;
    *)
      stride_security_option "$@"
      ((STRIDE_SECURITY_SHIFT > 0)) || stride_die "unknown option '$1' (see --help)"
      shift "$STRIDE_SECURITY_SHIFT"
      ;;
  esac
done

# ---- validation: everything is checked before anything starts --------------------------------
[[ -n "$services_csv" ]] || stride_die "no services given: use --services NAME[,NAME...] (see --help)"
declare -a services=()
stride_split_csv services "$services_csv"
((${#services[@]} > 0)) || stride_die "no services given in --services '$services_csv'"
declare -A is_service=()
for svc in "${services[@]}"; do
  stride_check_service_name "$svc"
  [[ -z "${is_service[$svc]:-}" ]] || stride_die "service '$svc' is listed twice in --services"
  is_service["$svc"]=1
done

stride_check_domain "$domain" "--domain"
domain=$((10#$domain))

number_re='^[0-9]+([.][0-9]+)?$'
[[ -z "$duration" || "$duration" =~ $number_re ]] || stride_die "--duration '$duration': expected seconds"
[[ "$grace" =~ $number_re ]] || stride_die "--grace '$grace': expected seconds"

# vendors: bare items set the default, NAME=VENDOR items one service
declare -A vendor_of=()
default_vendor=""
declare -a dds_items=()
stride_split_csv dds_items "$dds_spec"
((${#dds_items[@]} > 0)) || stride_die "--dds '$dds_spec': no vendor given"
for item in "${dds_items[@]}"; do
  if [[ "$item" == *=* ]]; then
    svc="${item%%=*}"
    [[ -n "${is_service[$svc]:-}" ]] ||
      stride_die "--dds '$item': '$svc' is not one of the services (${services_csv})"
    stride_check_vendor "${item#*=}" "--dds $item"
    vendor_of["$svc"]="${item#*=}"
  else
    stride_check_vendor "$item" "--dds $item"
    default_vendor="$item"
  fi
done
[[ -n "$default_vendor" ]] || default_vendor="${STRIDE_DDS:-fast}"
for svc in "${services[@]}"; do
  [[ -n "${vendor_of[$svc]:-}" ]] || vendor_of["$svc"]="$default_vendor"
  stride_check_vendor "${vendor_of[$svc]}" "vendor of service '$svc'"
done

for svc in "${!extra_args[@]}"; do
  [[ -n "${is_service[$svc]:-}" ]] || stride_die "--arg $svc=...: '$svc' is not one of the services"
done
stride_restart_configure "$restart_spec" "$restart_backoff" "${services[@]}"

[[ -d "$bin_dir" ]] || stride_die "binary folder '$bin_dir' does not exist (build first: deploy/build.sh, or pass --bin)"
bin_dir="$(cd "$bin_dir" && pwd)"
declare -a unknown=()
for svc in "${services[@]}"; do
  [[ -x "$bin_dir/stride-$svc" ]] || unknown+=("$svc")
done
if ((${#unknown[@]} > 0)); then
  available="$(cd "$bin_dir" && find . -maxdepth 1 -name 'stride-*' -type f -perm -u+x -printf '%f\n' |
    sed 's/^stride-//' | sort | paste -sd ' ')"
  stride_die "unknown service(s): ${unknown[*]} (no executable stride-<name> in $bin_dir; available: ${available:-none})"
fi

if [[ -n "$scenario" ]]; then
  [[ -f "$scenario" && -r "$scenario" ]] || stride_die "--scenario: cannot read file '$scenario'"
  scenario="$(cd "$(dirname "$scenario")" && pwd)/$(basename "$scenario")"
fi
# link faults: the services parse them (stride::bus::loadLinkFaults); check them here first with
# the same parser, so that a bad one stops the launch before anything starts
if [[ -n "$faults_text" || -n "$scenario" || -n "${STRIDE_LINK_FAULTS:-}" ]]; then
  if [[ -x "$bin_dir/stride-link-faults" ]]; then
    declare -a check_cmd=("$bin_dir/stride-link-faults")
    [[ -n "$scenario" ]] && check_cmd+=(--scenario "$scenario")
    for f in "${faults_list[@]}"; do check_cmd+=(--faults "$f"); done
    if ! faults_out="$("${check_cmd[@]}" 2>&1)"; then
      stride_die "${faults_out##*$'\n'}"
    fi
  elif [[ -n "$faults_text" ]]; then
    stride_die "--faults: cannot check them: no stride-link-faults in $bin_dir (build it)"
  fi
fi

# hosts: one per service unless --place groups them
declare -A host_of=()
declare -a host_names=()
if ((use_hosts)); then
  [[ -z "$peers_csv" ]] || stride_die "--hosts/--place and --peers exclude each other"
  declare -a place_items=()
  stride_split_csv place_items "$place_spec"
  for item in "${place_items[@]}"; do
    [[ "$item" == *=* ]] || stride_die "--place '$item': expected SERVICE=HOST"
    svc="${item%%=*}" host="${item#*=}"
    [[ -n "${is_service[$svc]:-}" ]] || stride_die "--place '$item': '$svc' is not one of the services"
    [[ "$host" =~ ^[a-z][a-z0-9]{0,7}$ ]] ||
      stride_die "--place '$item': bad host name '$host' (1-8 lowercase letters and digits)"
    host_of["$svc"]="$host"
  done
  for svc in "${services[@]}"; do
    if [[ -z "${host_of[$svc]:-}" ]]; then
      host_of["$svc"]="h${#host_names[@]}"
      # a generated name must not collide with a --place name
      while [[ " ${place_spec//[,=]/ } " == *" ${host_of[$svc]} "* ]]; do host_of["$svc"]+="x"; done
    fi
    [[ " ${host_names[*]} " == *" ${host_of[$svc]} "* ]] || host_names+=("${host_of[$svc]}")
  done
  if ! reason="$(stride_hosts_check)"; then
    stride_die "--hosts: cannot create emulated hosts: $reason"
  fi
fi
if [[ -n "$peers_csv" || -n "$own_address" ]]; then
  [[ -n "$peers_csv" && -n "$own_address" ]] || stride_die "--peers and --address go together"
  declare -a peer_list=()
  stride_split_csv peer_list "$peers_csv"
  for peer in "${peer_list[@]}"; do stride_check_ipv4 "$peer"; done
  stride_check_ipv4 "$own_address"
fi

stride_shm_parse "$shm_spec" "--shm"
if ((use_hosts && (STRIDE_SHM_FAST || STRIDE_SHM_CYCLONE))); then
  # /dev/shm and RouDi are machine-wide: shared memory would carry data between emulated hosts
  # past the network under test
  stride_die "--shm $shm_spec and --hosts/--place exclude each other: the emulated hosts share /dev/shm"
fi
need_roudi=0
if ((STRIDE_SHM_CYCLONE)); then
  for svc in "${services[@]}"; do [[ "${vendor_of[$svc]}" == cyclone ]] && need_roudi=1; done
fi
declare -a service_vendors=()
for svc in "${services[@]}"; do service_vendors+=("$svc=${vendor_of[$svc]}"); done
stride_security_validate "$([[ -n "$peers_csv" ]] && echo 1 || echo 0)" "$bin_dir" "${service_vendors[@]}"

if [[ -z "$log_dir" ]]; then
  log_dir="$root/logs/launch-$(date +%Y%m%d-%H%M%S)-$$"
fi
if ((!dry_run)); then
  mkdir -p "$log_dir" || stride_die "cannot create log folder '$log_dir'"
  log_dir="$(cd "$log_dir" && pwd)"
  : >"$log_dir/launch.log" || stride_die "cannot write into log folder '$log_dir'"
fi

# ---- supervision ------------------------------------------------------------------------------
declare -A service_of=() # pid -> service
declare -A restart_timer_of=() # pid of a restart back-off sleep -> the service it restarts
timer_pid=""
stop_reason=""
first_failure=0

note() {
  stride_log "$*"
  if ((!dry_run)); then printf '%s %s\n' "$(date +%T.%3N)" "$*" >>"$log_dir/launch.log"; fi
}

# shellcheck disable=SC2317 # trap handlers
cleanup() {
  if [[ -n "$timer_pid" ]] && stride_is_running "$timer_pid"; then kill "$timer_pid" 2>/dev/null; fi
  if [[ -n "${ticker_pid:-}" ]] && stride_is_running "$ticker_pid"; then kill "$ticker_pid" 2>/dev/null; fi
  local t
  for t in "${!restart_timer_of[@]}"; do kill "$t" 2>/dev/null; done
  if ((${#STRIDE_NETNS_CREATED[@]} > 0)); then
    stride_hosts_destroy
    note "removed emulated hosts"
  fi
  if [[ -n "$STRIDE_ROUDI_PID" ]]; then
    stride_roudi_stop
    note "stopped the iceoryx RouDi"
  fi
}
trap cleanup EXIT
# shellcheck disable=SC2317 # trap handler
on_signal() { [[ -n "$stop_reason" ]] || stop_reason="$1"; }
trap 'on_signal SIGINT' INT
trap 'on_signal SIGTERM' TERM
trap 'on_signal SIGHUP' HUP

live_pids() {
  local pid
  for pid in "${!service_of[@]}"; do
    if stride_is_running "$pid"; then printf '%s\n' "$pid"; fi
  done
}

# SIGTERM to every live service, SIGKILL to those still alive after the grace period, then reap.
stop_all() {
  local pid svc status
  local -a alive
  mapfile -t alive < <(live_pids)
  for pid in "${alive[@]}"; do
    note "stopping ${service_of[$pid]} (pid $pid)"
    kill -TERM "$pid" 2>/dev/null
  done
  local deadline_ms
  deadline_ms=$(awk -v g="$grace" 'BEGIN { printf "%d", g * 1000 }')
  local waited_ms=0
  while ((waited_ms < deadline_ms)); do
    mapfile -t alive < <(live_pids)
    ((${#alive[@]} == 0)) && break
    sleep 0.05
    waited_ms=$((waited_ms + 50))
  done
  mapfile -t alive < <(live_pids)
  local -A killed=()
  for pid in "${alive[@]}"; do
    note "${service_of[$pid]} (pid $pid) ignored SIGTERM for ${grace} s: SIGKILL"
    kill -KILL "$pid" 2>/dev/null
    killed["$pid"]=1
  done
  for pid in "${!service_of[@]}"; do
    svc="${service_of[$pid]}"
    wait "$pid" 2>/dev/null
    status=$?
    # a service stopped by our SIGTERM that exits 0, or dies of that SIGTERM, stopped cleanly
    if ((status != 0 && status != 143)); then
      note "$svc (pid $pid) stopped with $(stride_describe_status "$status")"
      ((first_failure == 0)) && first_failure=$status
    else
      note "$svc (pid $pid) stopped"
    fi
    stride_report_exit "$svc" "$pid" "$status" "$([[ -n "${killed[$pid]:-}" ]] && echo killed_after_grace || echo stopped)"
    unset 'service_of[$pid]'
  done
}

# The services that take part in the plant's lockstep handshake with a LockstepAck (docs/gait.md
# "Lockstep"): the plant waits for those of them that run. The planners: the MPC and the two
# baselines (they share the MPC's planning protocol, stride/interface/planner_cycle.hpp); and
# perception, which acks each HeightScan once its TerrainEstimate is out.
LOCKSTEP_ACKERS=(mpc wmg hlip perception)
plant_ack_from() {
  local svc list=""
  for svc in "${LOCKSTEP_ACKERS[@]}"; do
    [[ -n "${is_service[$svc]:-}" ]] && list+="${list:+,}$svc"
  done
  printf '%s' "$list"
}

# The planners: they publish LocomotionPlan. When one runs, the whole-body controller waits in
# lockstep for its first plan (stride-wbc --await-first-plan: no earlier plan announces it, and
# across hosts it can reach the controller after the plant's first states; docs/gait.md).
PLANNERS=(mpc wmg hlip)
starts_planner() {
  local svc
  for svc in "${PLANNERS[@]}"; do [[ -n "${is_service[$svc]:-}" ]] && return 0; done
  return 1
}

# Builds the command and environment of one service into the arrays cmd and env_list.
compose() {
  local svc="$1" vendor="${vendor_of[$1]}" arg
  cmd=("$bin_dir/stride-$svc" --dds "$vendor" --domain "$domain")
  [[ -n "$scenario" ]] && cmd+=(--scenario "$scenario")
  if [[ "$svc" == plant && "${extra_args[plant]:-}" != *--ack-from* ]]; then
    local acks
    acks="$(plant_ack_from)"
    [[ -n "$acks" ]] && cmd+=(--ack-from "$acks")
  fi
  if [[ "$svc" == wbc && "${extra_args[wbc]:-}" != *--await-first-plan* ]] && starts_planner; then
    cmd+=(--await-first-plan)
  fi
  if [[ -n "${extra_args[$svc]:-}" ]]; then
    local IFS=$'\x1f'
    for arg in ${extra_args[$svc]}; do cmd+=("$arg"); done
  fi
  cmd+=("${common_args[@]}")
  env_list=("STRIDE_DDS=$vendor" "STRIDE_DOMAIN=$domain" "STRIDE_SERVICE=$svc" "STRIDE_LOG_DIR=$log_dir")
  [[ -n "$scenario" ]] && env_list+=("STRIDE_SCENARIO=$scenario")
  [[ -n "$faults_text" ]] && env_list+=("STRIDE_LINK_FAULTS=${faults_text%$'\n'}")
  mapfile -t -O "${#env_list[@]}" env_list < <(stride_security_env "$svc")
  if ((use_hosts)); then
    env_list+=("STRIDE_HOST=${host_of[$svc]}")
    mapfile -t -O "${#env_list[@]}" env_list < <(stride_host_env "$log_dir/hosts/${host_of[$svc]}")
  elif [[ -n "$peers_csv" ]]; then
    mapfile -t -O "${#env_list[@]}" env_list < <(stride_host_env "$log_dir/profiles")
  elif ((STRIDE_SHM_FAST || STRIDE_SHM_CYCLONE)); then
    mapfile -t -O "${#env_list[@]}" env_list < <(stride_shm_env "${STRIDE_PROFILE_DIR:-$root/deploy/profiles}")
  fi
  return 0
}

stride_security_prepare "$log_dir" "$bin_dir" "$dry_run" "${service_vendors[@]}"
if ((dry_run)); then
  ((need_roudi)) && printf 'roudi: %s -c %s -l info -m off (unless one runs already)\n' \
    "$STRIDE_ROUDI_BIN" "$STRIDE_ROUDI_CONFIG"
  for svc in "${services[@]}"; do
    compose "$svc"
    where=""
    ((use_hosts)) && where=" on host ${host_of[$svc]}"
    printf '%s%s: %s %s\n' "$svc" "$where" "${env_list[*]}" "${cmd[*]}"
  done
  exit 0
fi

note "log folder $log_dir"
note "$(stride_security_note)"
if ((use_hosts)); then
  prefix="stride-$$-"
  if ! stride_hosts_create "$prefix" "${host_names[@]}" 2>>"$log_dir/launch.log"; then
    stride_die 1 "--hosts: setting up the emulated hosts failed (details in $log_dir/launch.log)"
  fi
  declare -a all_addresses=()
  for host in "${STRIDE_HOST_ORDER[@]}"; do all_addresses+=("${STRIDE_HOST_ADDR[$host]}"); done
  for host in "${STRIDE_HOST_ORDER[@]}"; do
    stride_write_host_profiles "$log_dir/hosts/$host" "${STRIDE_HOST_ADDR[$host]}" "${all_addresses[@]}"
    note "host $host: namespace ${STRIDE_HOST_NS[$host]}, address ${STRIDE_HOST_ADDR[$host]}"
  done
elif [[ -n "$peers_csv" ]]; then
  stride_write_host_profiles "$log_dir/profiles" "$own_address" "${peer_list[@]}"
  note "unicast profiles for $own_address with peers ${peer_list[*]} in $log_dir/profiles"
fi
if ((STRIDE_SHM_FAST || STRIDE_SHM_CYCLONE)); then
  note "shared memory: fast $( ((STRIDE_SHM_FAST)) && echo on || echo off), cyclone $( ((STRIDE_SHM_CYCLONE)) && echo on || echo off)"
fi
if ((need_roudi)); then
  # not in a $(...) subshell: RouDi must be this shell's child and STRIDE_ROUDI_PID set here
  if ! stride_roudi_start "$log_dir/roudi.log" 2>"$log_dir/roudi.err"; then
    stride_die 1 "--shm $shm_spec: cannot start the iceoryx RouDi: $(cat "$log_dir/roudi.err")"
  fi
  if [[ -n "$STRIDE_ROUDI_PID" ]]; then
    note "started the iceoryx RouDi (pid $STRIDE_ROUDI_PID, log $log_dir/roudi.log)"
  else
    note "an iceoryx RouDi already runs on this machine: using it, leaving it running"
  fi
fi

# Starts one service (again, after a restart: its log is appended to).
start_service() {
  local svc="$1" pid where="" again="${2:-}"
  compose "$svc"
  if ((use_hosts)); then
    # `ip netns exec` and `env` exec in place: the pid we record is the service's own
    ip netns exec "${STRIDE_HOST_NS[${host_of[$svc]}]}" env "${env_list[@]}" "${cmd[@]}" \
      </dev/null >>"$log_dir/$svc.log" 2>&1 &
  else
    env "${env_list[@]}" "${cmd[@]}" </dev/null >>"$log_dir/$svc.log" 2>&1 &
  fi
  pid=$!
  service_of["$pid"]="$svc"
  stride_restart_started "$svc"
  stride_report_start "$svc" "$pid"
  printf '%s %s\n' "$svc" "$pid" >>"$log_dir/launch.pids"
  ((use_hosts)) && where=", host ${host_of[$svc]}"
  note "${again:+re}started $svc (pid $pid, dds ${vendor_of[$svc]}, domain $domain$where): ${cmd[*]}"
}

: >"$log_dir/launch.pids"
stride_report_begin
for svc in "${services[@]}"; do
  : >"$log_dir/$svc.log"
  start_service "$svc"
done

if [[ -n "$duration" ]]; then
  sleep "$duration" &
  timer_pid=$!
fi

# Wait for the first process to end (or a signal). `wait -n -p` names the pid that ended.
status=0
# A 0.2 s ticker is waited for too: bash 5.2's `wait -n` misses a child that ended while the
# launcher ran a command substitution (it then waits for the next one: a test that killed a service
# right after its start hung in 2 of 17 runs; a restart's back-off timer or --duration's can end
# likewise), so each tick looks, by pid in /proc, for a service or timer that is gone and handles
# it as if `wait -n` had named it, and re-checks the stop reason.
ticker_pid=""
while [[ -z "$stop_reason" ]]; do
  done_pid=""
  if [[ -z "$ticker_pid" ]]; then
    sleep 0.2 &
    ticker_pid=$!
  fi
  wait -n -p done_pid "${!service_of[@]}" ${timer_pid:+"$timer_pid"} "${!restart_timer_of[@]}" "$ticker_pid"
  status=$?
  [[ -n "$stop_reason" ]] && break
  if [[ -z "$done_pid" ]]; then
    continue # interrupted without a pid: re-check the stop reason
  fi
  if [[ "$done_pid" == "$ticker_pid" ]]; then
    ticker_pid="" done_pid=""
    for pid in "${!service_of[@]}" ${timer_pid:+"$timer_pid"} "${!restart_timer_of[@]}"; do
      if ! stride_is_running "$pid"; then
        done_pid="$pid"
        wait "$pid" 2>/dev/null
        status=$?
        break
      fi
    done
    [[ -z "$done_pid" ]] && continue
  fi
  if [[ "$done_pid" == "$timer_pid" ]]; then
    timer_pid=""
    stop_reason="--duration ${duration} s elapsed"
    break
  fi
  if [[ -n "${restart_timer_of[$done_pid]:-}" ]]; then # a back-off ended: start it again
    svc="${restart_timer_of[$done_pid]}"
    unset 'restart_timer_of[$done_pid]'
    start_service "$svc" again
    continue
  fi
  svc="${service_of[$done_pid]:-?}"
  unset 'service_of[$done_pid]'
  stride_restart_decide "$svc" "$status"
  stride_report_exit "$svc" "$done_pid" "$status" "$([[ "$STRIDE_RESTART_ACTION" == restart ]] && echo restart || echo stop_run)"
  if [[ "$STRIDE_RESTART_ACTION" == "restart" ]]; then
    note "$svc (pid $done_pid) exited on its own: $STRIDE_RESTART_WHY"
    tail -n 3 "$log_dir/$svc.log" 2>/dev/null | sed "s/^/launch:   $svc| /" >&2
    sleep "$STRIDE_RESTART_DELAY" &
    restart_timer_of[$!]="$svc"
    continue
  fi
  if stride_restart_any; then
    note "$svc (pid $done_pid) exited on its own: $STRIDE_RESTART_WHY; stopping the others"
  else
    note "$svc (pid $done_pid) exited on its own with $(stride_describe_status "$status"); stopping the others"
  fi
  tail -n 5 "$log_dir/$svc.log" 2>/dev/null | sed "s/^/launch:   $svc| /" >&2
  first_failure=$status
  stop_reason="$svc exited"
done

note "stopping all services: $stop_reason"
stop_all
if stride_restart_any; then
  while read -r line; do [[ -n "$line" ]] && note "$line"; done < <(stride_restart_summary)
fi
if ((first_failure != 0)); then
  note "done, with a failure ($(stride_describe_status "$first_failure"))"
  stride_report_write "$log_dir/launch_summary.json" "$stop_reason" "$((first_failure > 255 ? 1 : first_failure))"
  exit "$((first_failure > 255 ? 1 : first_failure))"
fi
note "done"
stride_report_write "$log_dir/launch_summary.json" "$stop_reason" 0
exit 0
