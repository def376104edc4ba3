# shellcheck shell=bash
# shellcheck disable=SC2034 # the STRIDE_RESTART_* results are read by the sourcing script
# Restart policies of deploy/launch.sh: which services are started again when they exit, how
# often and after how long. Sourced, never executed.
#
#   --restart SPEC            "mpc=on-failure,wbc=always:3" or "on-failure,plant=no"
#                             POLICY: no (default) | on-failure (exit status != 0 or a signal) |
#                             always (also after exit 0); ":N" limits the restarts in a row (5)
#   --restart-backoff S[:MAX] first delay S seconds (0.5), doubled after each restart in a row,
#                             at most MAX (8)
#
# "In a row": a service that ran at least STRIDE_RESTART_STABLE_S seconds (10) before it exited
# starts again from the first delay and a fresh limit. The launcher asks stride_restart_decide
# what to do when a service exits on its own, and reports the answer (which service, how it
# ended, what was done) in launch.log; stride_restart_summary lists the restarts at the end.
#
#   stride_restart_configure SPEC BACKOFF SERVICE...   validate and store (stride_die on bad input)
#   stride_restart_started SERVICE                     a (re)start happened now
#   stride_restart_decide SERVICE STATUS               sets STRIDE_RESTART_ACTION (restart|stop),
#                                                      STRIDE_RESTART_DELAY (s), STRIDE_RESTART_WHY
#   stride_restart_summary                             one line per service that was restarted

declare -gA STRIDE_RESTART_POLICY=()  # service -> no | on-failure | always
declare -gA STRIDE_RESTART_LIMIT=()   # service -> restarts in a row allowed
declare -gA STRIDE_RESTART_STREAK=()  # service -> restarts in a row so far
declare -gA STRIDE_RESTART_TOTAL=()   # service -> restarts in this run
declare -gA STRIDE_RESTART_HOW=()     # service -> how its exits ended, comma-separated
declare -gA STRIDE_RESTART_SINCE=()   # service -> $EPOCHREALTIME of its last start
STRIDE_RESTART_INITIAL=0.5
STRIDE_RESTART_MAX=8
STRIDE_RESTART_STABLE_S="${STRIDE_RESTART_STABLE_S:-10}"
STRIDE_RESTART_DEFAULT_LIMIT=5
STRIDE_RESTART_ACTION=""
STRIDE_RESTART_DELAY=0
STRIDE_RESTART_WHY=""

stride__restart_policy_check() {
  local item="$1" policy="$2" limit="$3"
  case "$policy" in
    no | on-failure | always) ;;
    *) stride_die "--restart '$item': unknown policy '$policy' (expected no, on-failure or always)" ;;
  esac
  if [[ -n "$limit" ]] && ! [[ "$limit" =~ ^[0-9]+$ && $((10#$limit)) -ge 1 && $((10#$limit)) -le 1000 ]]; then
    stride_die "--restart '$item': bad restart limit '$limit' (expected an integer in 1..1000)"
  fi
}

stride_restart_configure() {
  local spec="$1" backoff="$2"
  shift 2
  local -a items=()
  local item svc value policy limit default_policy="no" default_limit="$STRIDE_RESTART_DEFAULT_LIMIT"
  local -A listed=()
  for svc in "$@"; do listed["$svc"]=1; done
  stride_split_csv items "$spec"
  local -A own_policy=() own_limit=()
  for item in "${items[@]}"; do
    if [[ "$item" == *=* ]]; then
      svc="${item%%=*}" value="${item#*=}"
      [[ -n "${listed[$svc]:-}" ]] || stride_die "--restart '$item': '$svc' is not one of the services"
    else
      svc="" value="$item"
    fi
    policy="${value%%:*}" limit=""
    [[ "$value" == *:* ]] && limit="${value#*:}"
    stride__restart_policy_check "$item" "$policy" "$limit"
    if [[ -z "$svc" ]]; then
      default_policy="$policy"
      [[ -n "$limit" ]] && default_limit=$((10#$limit))
    else
      own_policy["$svc"]="$policy"
      [[ -n "$limit" ]] && own_limit["$svc"]=$((10#$limit))
    fi
  done
  for svc in "$@"; do
    STRIDE_RESTART_POLICY["$svc"]="${own_policy[$svc]:-$default_policy}"
    STRIDE_RESTART_LIMIT["$svc"]="${own_limit[$svc]:-$default_limit}"
    STRIDE_RESTART_STREAK["$svc"]=0
    STRIDE_RESTART_TOTAL["$svc"]=0
  done
  if [[ -n "$backoff" ]]; then
    local number_re='^[0-9]+([.][0-9]+)?$' initial="${backoff%%:*}" max=""
    [[ "$backoff" == *:* ]] && max="${backoff#*:}"
    [[ "$initial" =~ $number_re ]] ||
      stride_die "--restart-backoff '$backoff': expected SECONDS or SECONDS:MAX"
    [[ -z "$max" || "$max" =~ $number_re ]] ||
      stride_die "--restart-backoff '$backoff': expected SECONDS or SECONDS:MAX"
    [[ -z "$max" ]] && max="$(awk -v a="$initial" -v b="$STRIDE_RESTART_MAX" 'BEGIN { print (a > b ? a : b) }')"
    if awk -v a="$initial" -v b="$max" 'BEGIN { exit !(a > b) }'; then
      stride_die "--restart-backoff '$backoff': the first delay is longer than the maximum"
    fi
    STRIDE_RESTART_INITIAL="$initial"
    STRIDE_RESTART_MAX="$max"
  fi
  return 0
}

# True when any service has a policy other than "no".
stride_restart_any() {
  local svc
  for svc in "${!STRIDE_RESTART_POLICY[@]}"; do
    [[ "${STRIDE_RESTART_POLICY[$svc]}" == "no" ]] || return 0
  done
  return 1
}

stride_restart_started() { STRIDE_RESTART_SINCE["$1"]="$EPOCHREALTIME"; }

# Decides what to do about SERVICE, which exited on its own with wait status STATUS.
stride_restart_decide() {
  local svc="$1" status="$2" how ran policy limit streak
  how="$(stride_describe_status "$status")"
  ran="$(awk -v a="${STRIDE_RESTART_SINCE[$svc]:-$EPOCHREALTIME}" -v b="$EPOCHREALTIME" \
    'BEGIN { printf "%.1f", b - a }')"
  policy="${STRIDE_RESTART_POLICY[$svc]:-no}"
  limit="${STRIDE_RESTART_LIMIT[$svc]:-$STRIDE_RESTART_DEFAULT_LIMIT}"
  STRIDE_RESTART_HOW["$svc"]+="${STRIDE_RESTART_HOW[$svc]:+, }$how"
  if awk -v r="$ran" -v s="$STRIDE_RESTART_STABLE_S" 'BEGIN { exit !(r >= s) }'; then
    STRIDE_RESTART_STREAK["$svc"]=0
  fi
  streak="${STRIDE_RESTART_STREAK[$svc]:-0}"
  STRIDE_RESTART_ACTION="stop"
  STRIDE_RESTART_DELAY=0
  if [[ "$policy" == "no" ]]; then
    STRIDE_RESTART_WHY="$how after $ran s; restart policy no"
    return 0
  fi
  if [[ "$policy" == "on-failure" && "$status" -eq 0 ]]; then
    STRIDE_RESTART_WHY="$how after $ran s; restart policy on-failure: a clean exit is not restarted"
    return 0
  fi
  if ((streak >= limit)); then
    STRIDE_RESTART_WHY="$how after $ran s; restart policy $policy: limit of $limit restarts in a row reached"
    return 0
  fi
  STRIDE_RESTART_DELAY="$(awk -v i="$STRIDE_RESTART_INITIAL" -v m="$STRIDE_RESTART_MAX" -v n="$streak" \
    'BEGIN { d = i * 2 ^ n; if (d > m) d = m; printf "%g", d }')"
  STRIDE_RESTART_STREAK["$svc"]=$((streak + 1))
  STRIDE_RESTART_TOTAL["$svc"]=$((${STRIDE_RESTART_TOTAL[$svc]:-0} + 1))
  STRIDE_RESTART_ACTION="restart"
  STRIDE_RESTART_WHY="$how after $ran s; restart policy $policy: restart $((streak + 1)) of $limit in a row, in ${STRIDE_RESTART_DELAY} s"
  return 0
}

# "restarts: mpc 2 (killed by SIGKILL, exit status 1)" per restarted service, one per line.
stride_restart_summary() {
  local svc
  for svc in "${!STRIDE_RESTART_TOTAL[@]}"; do
    if ((${STRIDE_RESTART_TOTAL[$svc]} > 0)); then
      printf 'restarts: %s %d (it ended: %s)\n' "$svc" "${STRIDE_RESTART_TOTAL[$svc]}" "${STRIDE_RESTART_HOW[$svc]}"
    fi
  done
}

# ---- the run summary: LOGS/launch_summary.json ---------------------------------------------------
# Every start and every end of every service, how it ended (exit status or signal) and what the
# launcher did about it, in one JSON file written when the launcher ends (docs/deploy.md, "The run
# summary"); launch.log has the same in prose.
#
#   stride_report_begin                           the launcher's clock starts now
#   stride_report_start SERVICE PID               a (re)start
#   stride_report_exit SERVICE PID STATUS ACTION  an end; ACTION: restart | stop_run | stopped
#                                                 (by the launcher) | killed_after_grace
#   stride_report_write FILE STOP_REASON EXIT_STATUS
declare -gA STRIDE_REPORT_STARTS=()  # service -> starts
declare -gA STRIDE_REPORT_EVENTS=()  # service -> JSON objects, comma-separated
declare -ga STRIDE_REPORT_ORDER=()   # services in the order first started
STRIDE_REPORT_T0=""

stride_report_begin() { STRIDE_REPORT_T0="$EPOCHREALTIME"; }

stride__report_now() {
  awk -v a="${STRIDE_REPORT_T0:-$EPOCHREALTIME}" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.3f", b - a }'
}

# A JSON string (service names, signal names and reasons are plain text; escape \ and ").
stride__json_string() {
  local s="${1//\\/\\\\}"
  s="${s//\"/\\\"}"
  printf '"%s"' "$s"
}

stride_report_start() {
  local svc="$1" pid="$2"
  [[ -n "${STRIDE_REPORT_STARTS[$svc]:-}" ]] || STRIDE_REPORT_ORDER+=("$svc")
  STRIDE_REPORT_STARTS["$svc"]=$((${STRIDE_REPORT_STARTS[$svc]:-0} + 1))
  local event
  event="{\"event\": \"start\", \"pid\": $pid, \"at_s\": $(stride__report_now)}"
  STRIDE_REPORT_EVENTS["$svc"]+="${STRIDE_REPORT_EVENTS[$svc]:+, }$event"
}

stride_report_exit() {
  local svc="$1" pid="$2" status="$3" action="$4" ran signal="null" code="null" event
  ran="$(awk -v a="${STRIDE_RESTART_SINCE[$svc]:-$EPOCHREALTIME}" -v b="$EPOCHREALTIME" \
    'BEGIN { printf "%.3f", b - a }')"
  if ((status > 128 && status < 128 + 65)); then
    signal="$(stride__json_string "SIG$(kill -l "$((status - 128))" 2>/dev/null || echo "$((status - 128))")")"
  else
    code="$status"
  fi
  event="{\"event\": \"exit\", \"pid\": $pid, \"at_s\": $(stride__report_now), \"ran_s\": $ran"
  event+=", \"how\": $(stride__json_string "$(stride_describe_status "$status")")"
  event+=", \"exit_status\": $code, \"signal\": $signal, \"action\": $(stride__json_string "$action")"
  [[ "$action" == restart ]] && event+=", \"restart_in_s\": ${STRIDE_RESTART_DELAY:-0}"
  event+="}"
  STRIDE_REPORT_EVENTS["$svc"]+="${STRIDE_REPORT_EVENTS[$svc]:+, }$event"
}

stride_report_write() {
  local file="$1" reason="$2" exit_status="$3" svc first=1
  {
    printf '{\n  "stop_reason": %s,\n  "exit_status": %d,\n  "wall_s": %s,\n  "services": {' \
      "$(stride__json_string "$reason")" "$exit_status" "$(stride__report_now)"
    for svc in "${STRIDE_REPORT_ORDER[@]}"; do
      ((first)) || printf ','
      first=0
      printf '\n    %s: {"policy": %s, "limit": %s, "starts": %d, "restarts": %d,\n      "events": [%s]}' \
        "$(stride__json_string "$svc")" "$(stride__json_string "${STRIDE_RESTART_POLICY[$svc]:-no}")" \
        "${STRIDE_RESTART_LIMIT[$svc]:-$STRIDE_RESTART_DEFAULT_LIMIT}" "${STRIDE_REPORT_STARTS[$svc]:-0}" \
        "${STRIDE_RESTART_TOTAL[$svc]:-0}" "${STRIDE_REPORT_EVENTS[$svc]:-}"
    done
    printf '\n  }\n}\n'
  } >"$file"
}
