#!/usr/bin/env bash
# A soak run (issue #16 §4, docs/reliability.md "The soak"): a long realtime walk with every service,
# sampling each process's resident memory and each service's deadline-miss counter over time, then
# a plot and a verdict. A command, not a CI test (10 minutes of wall time by default).
#
#   deploy/soak.sh [--minutes M] [--domain D] [--out DIR] [--dds VENDOR] [--no-perception]
#                  [--bin DIR] [--warmup-min W]
#
# The walk: flat ground (an infinite plane: the straight walk of ~240 m at 0.4 m/s never leaves
# it), the plant's height scanner on and perception in the stack (the MPC plans on its estimate),
# realtime as a user runs it, the fall not ending the run (it is reported). Every second it samples
# VmRSS of each service's current pid (from the launcher's launch.pids; /proc/PID/status), the load
# average, and it records every ServiceHealth on the bus (a stride-topic observer), whose
# deadline_missed counter each service keeps. Outputs in DIR (default logs/soak-<time>):
#   rss.csv (t_s, service, pid, rss_kb), load.csv (t_s, load1), health.jsonl, logs/, run/,
#   soak.png (RSS per process; deadline misses per minute per service with the load), verdict.txt
#   (also printed). The verdict (deploy/soak_report.py):
#   - memory: the least-squares slope of each process's RSS after the warm-up (default 2 min)
#     is below 64 kB/min (a leak of one 64-byte allocation per tick of the 1 kHz plant is
#     3.8 MB/min), and its rise from the warm-up's end to the end is under 1 MB;
#   - misses: the deadline misses per minute of each service do not grow: the mean over the last
#     half after the warm-up is at most 1.5 x that of the first half + 60 (one a second).
#   Exit status 0 when both hold, 1 when not, 2 on bad input.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
minutes=10 domain="${STRIDE_DOMAIN:-0}" out="" dds=fast perception=1 warmup=2
bin="${STRIDE_BIN_DIR:-$root/build/bin}"
while (($#)); do
  case "$1" in
    --minutes) minutes="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --dds) dds="$2"; shift 2 ;;
    --bin) bin="$2"; shift 2 ;;
    --warmup-min) warmup="$2"; shift 2 ;;
    --no-perception) perception=0; shift ;;
    -h | --help) sed -n '2,26p' "$0"; exit 0 ;;
    *) echo "soak: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ "$minutes" =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "soak: --minutes '$minutes': expected a number" >&2; exit 2; }
[[ "$warmup" =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "soak: --warmup-min '$warmup': expected a number" >&2; exit 2; }
for b in stride-plant stride-mpc stride-wbc stride-topic; do
  [[ -x "$bin/$b" ]] || { echo "soak: no $bin/$b (build it, or --bin DIR)" >&2; exit 2; }
done
((perception)) && [[ ! -x "$bin/stride-perception" ]] && { echo "soak: no $bin/stride-perception (or --no-perception)" >&2; exit 2; }
out="${out:-$root/logs/soak-$(date +%Y%m%d-%H%M%S)}"
mkdir -p "$out" || exit 2
out="$(cd "$out" && pwd)"
seconds="$(awk -v m="$minutes" 'BEGIN { printf "%d", m * 60 }')"

# the scenario: walk_forward_scanned, realtime, the soak's length plus 5 s, a CSV row every 0.1 s
scenario="$out/soak_walk.yaml"
sed -e 's/^name: .*/name: soak_walk/' -e "s/^duration: .*/duration: $((seconds + 5))/" \
  -e 's/^mode: .*/mode: realtime/' -e 's/stop_on_fall: true/stop_on_fall: false/' \
  -e 's|folder: .*|folder: logs/soak_walk\n  decimation: 100|' \
  "$root/deploy/scenarios/walk_forward_scanned.yaml" >"$scenario"
services=plant,mpc,wbc
args=(--arg plant=--log-dir="$out/run")
if ((perception)); then
  services+=,perception
  args+=(--arg mpc=--terrain-source=estimate)
fi

echo "soak: $minutes min realtime walk ($services, dds $dds, domain $domain) into $out"
"$root/deploy/launch.sh" --services "$services" --dds "$dds" --domain "$domain" --bin "$bin" \
  --logs "$out/logs" --scenario "$scenario" "${args[@]}" --duration "$((seconds + 3))" \
  >"$out/launch.out" 2>&1 &
launcher=$!
"$bin/stride-topic" echo stride/service_health --dds "$dds" --domain "$domain" \
  --duration "$((seconds + 10))" >"$out/health.jsonl" 2>"$out/observer.log" &
observer=$!
trap 'kill -TERM "$launcher" "$observer" 2>/dev/null' INT TERM

echo "t_s,service,pid,rss_kb" >"$out/rss.csv"
echo "t_s,load1" >"$out/load.csv"
t0="$EPOCHREALTIME"
while kill -0 "$launcher" 2>/dev/null; do
  t="$(awk -v a="$t0" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.2f", b - a }')"
  if [[ -r "$out/logs/launch.pids" ]]; then
    # the current pid of each service is its last line
    while read -r svc pid; do
      rss="$(awk '/^VmRSS:/ { print $2 }' "/proc/$pid/status" 2>/dev/null)"
      [[ -n "$rss" ]] && echo "$t,$svc,$pid,$rss" >>"$out/rss.csv"
    done < <(awk '{ p[$1] = $2 } END { for (s in p) print s, p[s] }' "$out/logs/launch.pids")
  fi
  echo "$t,$(cut -d' ' -f1 /proc/loadavg)" >>"$out/load.csv"
  sleep 1
done
wait "$launcher"
launch_status=$?
kill -TERM "$observer" 2>/dev/null
wait "$observer" 2>/dev/null
echo "soak: launcher exit status $launch_status"
"$here/soak_report.py" "$out" --warmup-min "$warmup" --launch-status "$launch_status"
