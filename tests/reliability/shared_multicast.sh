#!/usr/bin/env bash
# Regression test of the Fast DDS 2.9.1 start-up abort (issue #16 §0, docs/bus.md "Fast DDS 2.9.1
# aborts when two Cyclone readers share a multicast locator"): one Fast DDS writer and two Cyclone
# DDS readers of stride/robot_state, three separate processes (stride-topic pub and hz), RUNS times.
#
#   shared_multicast.sh BIN_DIR DOMAIN shipped|multicast RUNS
#
# shipped    the Cyclone profile in deploy/profiles (the fix): in every run the writer must exit 0
#            and both readers must receive samples. Fails on the broken behaviour.
# multicast  the canary: the same Cyclone profile with <AllowMulticast>true</AllowMulticast> (what
#            deploy/profiles shipped before the fix). The writer must abort (SIGABRT, the assertion
#            in OutputTrafficManager.hpp) in at least one run, which shows that the 'shipped' check
#            detects the bug. When Debian's Fast DDS no longer aborts, this fails with a message
#            saying so: then the workaround may go, and so may this canary.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="$1" domain="$2" mode="$3" runs="$4"
topic_tool="$bin/stride-topic"
work="$(mktemp -d "${TMPDIR:-/tmp}/stride-shared-multicast.XXXXXX")"
trap 'rm -rf "$work"' EXIT

shipped_profile="$root/deploy/profiles/cyclonedds_loopback.xml"
case "$mode" in
  shipped) cyclone_profile="$shipped_profile" ;;
  multicast)
    cyclone_profile="$work/cyclonedds_multicast.xml"
    sed 's|<AllowMulticast>[a-z]*</AllowMulticast>|<AllowMulticast>true</AllowMulticast>|' \
      "$shipped_profile" >"$cyclone_profile"
    grep -q '<AllowMulticast>true</AllowMulticast>' "$cyclone_profile" || {
      echo "FAIL: could not make the multicast variant of $shipped_profile"
      exit 1
    }
    ;;
  *) echo "usage: shared_multicast.sh BIN_DIR DOMAIN shipped|multicast RUNS" >&2; exit 2 ;;
esac
export STRIDE_CYCLONEDDS_PROFILE="$cyclone_profile"
export STRIDE_FASTDDS_PROFILE="$root/deploy/profiles/fastdds_loopback.xml"

# samples READER_LOG: the total sample count of an hz log
samples() { awk '/samples in/ { gsub("\\(", "", $5); n += $5 } END { print n + 0 }' "$1"; }

aborted=0 failures=0
for run in $(seq "$runs"); do
  dir="$work/run$run"
  mkdir -p "$dir"
  "$topic_tool" --dds cyclone --domain "$domain" hz stride/robot_state --duration 4 >"$dir/r1.log" 2>&1 &
  r1=$!
  "$topic_tool" --dds cyclone --domain "$domain" hz stride/robot_state --duration 4 >"$dir/r2.log" 2>&1 &
  r2=$!
  sleep 0.3
  "$topic_tool" --dds fast --domain "$domain" pub stride/robot_state --rate 200 --duration 3 \
    >"$dir/w.log" 2>&1
  w_status=$?
  wait "$r1"; r1_status=$?
  wait "$r2"; r2_status=$?
  n1="$(samples "$dir/r1.log")" n2="$(samples "$dir/r2.log")"
  echo "run $run: Fast DDS writer exit $w_status; Cyclone readers exit $r1_status/$r2_status," \
       "samples $n1/$n2"
  if grep -q "Assertion" "$dir/w.log"; then
    grep -m1 "Assertion" "$dir/w.log" | sed 's/^/  writer| /'
  fi
  ((w_status == 134)) && aborted=$((aborted + 1))
  # 200 Hz for 3 s is 600 samples; discovery takes up to ~1 s (docs/bus.md, Known limits)
  if ((w_status != 0 || r1_status != 0 || r2_status != 0 || n1 < 200 || n2 < 200)); then
    failures=$((failures + 1))
    for f in w r1 r2; do sed "s/^/  $f| /" "$dir/$f.log"; done
  fi
  [[ "$mode" == multicast ]] && ((aborted > 0)) && break
done

if [[ "$mode" == shipped ]]; then
  if ((failures == 0)); then
    echo "ok: $runs runs, no process died, both Cyclone readers got the data"
    exit 0
  fi
  echo "FAIL: $failures of $runs runs failed ($aborted aborts of the Fast DDS writer)"
  exit 1
fi
if ((aborted > 0)); then
  echo "ok (canary): with multicast data locators the Fast DDS 2.9.1 writer still aborts," \
       "so the shipped profile's AllowMulticast=spdp is still needed"
  exit 0
fi
echo "FAIL (canary): the Fast DDS writer did not abort in $runs runs with Cyclone readers that" \
     "announce a shared multicast locator. If the installed Fast DDS has been fixed" \
     "($(dpkg-query -W -f='${Version}' libfastrtps2.9 2>/dev/null || echo '?')), the workaround" \
     "(AllowMulticast spdp in deploy/profiles/cyclonedds_loopback.xml) and this canary can go."
exit 1
