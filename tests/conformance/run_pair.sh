#!/usr/bin/env bash
# ctest driver of one conformance case for one vendor pair, as two processes:
#   run_pair.sh APP CASE PUB_VENDOR SUB_VENDOR DOMAIN [TIMEOUT_S]
# Starts the subscriber, then the publisher, waits for both (killing both, by pid, after
# TIMEOUT_S), prints both outputs, and passes only when both sides pass.
set -uo pipefail
app="$1" case_name="$2" pub_vendor="$3" sub_vendor="$4" domain="$5" limit="${6:-25}"
timeout_ms=$(((limit - 5) * 1000))
out="$(mktemp -d "${TMPDIR:-/tmp}/stride-conformance.XXXXXX")"
trap 'rm -rf "$out"' EXIT

"$app" --dds "$sub_vendor" --role sub --case "$case_name" --domain "$domain" \
  --timeout-ms "$timeout_ms" >"$out/sub.log" 2>&1 &
sub_pid=$!
"$app" --dds "$pub_vendor" --role pub --case "$case_name" --domain "$domain" \
  --timeout-ms "$timeout_ms" >"$out/pub.log" 2>&1 &
pub_pid=$!

# both sides time out by themselves; this only catches a hang (polling, so that no helper
# process outlives the test and holds ctest's pipe open)
end=$((SECONDS + limit))
while kill -0 "$pub_pid" 2>/dev/null || kill -0 "$sub_pid" 2>/dev/null; do
  if ((SECONDS >= end)); then
    echo "run_pair: hang after ${limit} s, killing both sides"
    kill -KILL "$pub_pid" "$sub_pid" 2>/dev/null
    break
  fi
  sleep 0.05
done
wait "$pub_pid"; pub_status=$?
wait "$sub_pid"; sub_status=$?

echo "== $case_name: publisher $pub_vendor -> subscriber $sub_vendor, domain $domain"
sed 's/^/pub| /' "$out/pub.log"
sed 's/^/sub| /' "$out/sub.log"
if ((pub_status == 0 && sub_status == 0)); then
  exit 0
fi
echo "FAILED: publisher exit $pub_status, subscriber exit $sub_status"
exit 1
