#!/usr/bin/env bash
# ctest driver of one libFuzzer target: fuzzes for SECONDS from a copy of the seed corpus plus the
# regression inputs, with a per-input timeout and leak detection; a crash, a timeout (hang) or a
# leak fails the test and leaves the input in ARTIFACTS (default: the build's fuzz-artifacts/NAME).
# Prints the executions done, for docs/reliability.md.
#   run_fuzz.sh FUZZER NAME CORPUS_DIR REGRESSION_DIR SECONDS
set -uo pipefail
fuzzer="$1" name="$2" corpus="$3" regressions="$4" seconds="$5"
artifacts="${STRIDE_FUZZ_ARTIFACTS:-$(dirname "$fuzzer")/../fuzz-artifacts}/$name"
work="$(mktemp -d "${TMPDIR:-/tmp}/stride-fuzz-$name.XXXXXX")"
trap 'rm -rf "$work"' EXIT
mkdir -p "$artifacts" "$work/corpus"
cp "$corpus"/* "$work/corpus/" 2>/dev/null
[[ -d "$regressions" ]] && cp "$regressions"/* "$work/corpus/" 2>/dev/null
max_len=$(($(find "$work/corpus" -type f -printf '%s\n' | sort -n | tail -1) + 1024))
"$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len="$max_len" \
  -detect_leaks=1 -print_final_stats=1 -artifact_prefix="$artifacts/" "$work/corpus" \
  >"$work/log" 2>&1
status=$?
grep -E "stat::number_of_executed_units|stat::peak_rss_mb|stat::new_units_added" "$work/log" |
  sed "s/^/$name: /"
if ((status != 0)); then
  tail -n 60 "$work/log"
  echo "FAIL: fuzz_$name found a problem (exit $status); input(s) in $artifacts:"
  ls -l "$artifacts"
  exit 1
fi
echo "ok: fuzz_$name, $seconds s, no crash, hang or leak"
