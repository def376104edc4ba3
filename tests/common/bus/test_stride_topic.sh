#!/bin/bash
# stride-topic end to end: bad input gives a one-line error and a non-zero exit; echo, hz and list
# see what pub sends, across separate processes and both DDS vendors on loopback.
# usage: test_stride_topic.sh BIN_DIR
set -u
tool="$1/stride-topic"
domain=125  # kTestStrideTopic in common/bus/include/stride/bus/test_domains.hpp
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect_error RC NEEDLE CMD...: exit code RC and one stderr line containing NEEDLE
expect_error() {
  local want_rc="$1" needle="$2"; shift 2
  local err rc
  err=$(timeout 20 "$@" 2>&1 >/dev/null); rc=$?
  [ "$rc" -eq "$want_rc" ] || fail "'$*' exited $rc, expected $want_rc ($err)"
  grep -q -- "$needle" <<<"$err" || fail "'$*' error does not name '$needle': $err"
  # set-up errors are one line; usage errors add the usage line
  if [ "$want_rc" -eq 1 ] && [ "$(grep -c . <<<"$err")" -ne 1 ]; then fail "'$*' error is not one line: $err"; fi
}

expect_error 1 "'rti'" "$tool" list --dds rti
expect_error 1 "'999'" "$tool" list --dds inproc --domain 999
expect_error 2 "unknown topic 'stride/nope'" "$tool" echo stride/nope --dds inproc
expect_error 2 "unknown command 'ech'" "$tool" ech stride/robot_state
STRIDE_FASTDDS_PROFILE=/nonexistent.xml expect_error 1 "/nonexistent.xml" "$tool" list --dds fast
STRIDE_CYCLONEDDS_PROFILE=/nonexistent.xml expect_error 1 "/nonexistent.xml" "$tool" list --dds cyclone

# a Cyclone writer, a Fast DDS echo and a Cyclone hz in separate processes
out=$(mktemp); hzout=$(mktemp)
timeout 20 "$tool" echo stride/robot_state --dds fast --domain "$domain" --count 2 >"$out" 2>&1 &
echo_pid=$!
timeout 20 "$tool" hz stride/robot_state --dds cyclone --domain "$domain" --window 1 --count 2 >"$hzout" 2>&1 &
hz_pid=$!
# an idle reader that list must count
timeout 20 "$tool" echo stride/velocity_command --dds cyclone --domain "$domain" --duration 4 >/dev/null 2>&1 &
idle_pid=$!
sleep 0.5
timeout 20 "$tool" pub stride/robot_state --dds cyclone --domain "$domain" --rate 200 --count 700 >/dev/null 2>&1 &
pub_pid=$!
# list (Fast DDS) sees the Cyclone writer and the idle Cyclone reader of other processes
listing=$(timeout 20 "$tool" list --dds fast --domain "$domain" --wait 1)
grep -qE '^stride/robot_state +stride::RobotState +1 +[0-9]+ +[1-9]' <<<"$listing" ||
  fail "list does not show 1 writer (and samples) on stride/robot_state: $listing"
grep -qE '^stride/velocity_command +stride::VelocityCommand +0 +1 ' <<<"$listing" ||
  fail "list does not show 1 reader on stride/velocity_command: $listing"
wait "$pub_pid" || fail "pub exited non-zero"
wait "$echo_pid" || fail "echo exited non-zero: $(cat "$out")"
wait "$hz_pid" || fail "hz exited non-zero: $(cat "$hzout")"
wait "$idle_pid" || fail "idle echo exited non-zero"
[ "$(grep -c '"source_id":"stride-topic"' "$out")" -eq 2 ] || fail "echo did not print 2 JSON samples: $(cat "$out")"
# the second window is in steady state: roughly 200 Hz from one writer
grep -qE 'rate (1[5-9][0-9]|2[0-4][0-9])\.[0-9] Hz.*writers 1' <(tail -1 "$hzout") ||
  fail "hz did not report ~200 Hz from 1 writer: $(cat "$hzout")"
rm -f "$out" "$hzout"

[ "$failures" -eq 0 ] && echo "stride-topic: all checks passed"
exit "$failures"
