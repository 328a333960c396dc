#!/usr/bin/env bash
# Runs one libFuzzer target (tests/fuzz/CMakeLists.txt):
#   run_fuzzer.sh FUZZER regressions WORK REGRESSION_DIR SEED_DIR...   every file once
#   run_fuzzer.sh FUZZER SECONDS WORK DICT SEED_DIR...                  fuzz for SECONDS
# and prints one line of what it did. Exits non-zero on any crash, hang, leak or sanitizer report.
set -euo pipefail
fuzzer=$1 mode=$2 work=$3 extra=$4
shift 4
name=$(basename "$fuzzer")
rm -rf "$work" && mkdir -p "$work/corpus" "$work/artifacts"
log="$work/fuzzer.log"
common=(-artifact_prefix="$work/artifacts/" -timeout=10 -rss_limit_mb=2560 -print_final_stats=1)
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
if [ "$mode" = regressions ]; then
  # Files given one by one are run once each, the directories' files included.
  files=()
  for d in "$extra" "$@"; do
    [ -d "$d" ] && while IFS= read -r -d '' f; do files+=("$f"); done < <(find "$d" -type f -print0 | sort -z)
  done
  "$fuzzer" "${common[@]}" "${files[@]}" >"$log" 2>&1 || status=$?
  [ $status -eq 0 ] && echo "$name: ${#files[@]} regression and seed inputs run once, none failed"
else
  # A fixed seed: the same mutations in the same order on every machine (only how many fit in
  # the time differs). New inputs go to work/corpus; the seed folders are read, never written.
  "$fuzzer" "${common[@]}" -seed=1 -max_total_time="$mode" -dict="$extra" -max_len=65536 \
    "$work/corpus" "$@" >"$log" 2>&1 || status=$?
  if [ $status -eq 0 ]; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    echo "$name: $runs executions in $mode s, corpus $(ls "$work/corpus" | wc -l) new inputs, no crash, hang, leak or sanitizer report"
  fi
fi
if [ $status -ne 0 ]; then
  tail -n 60 "$log"
  echo "$name FAILED (exit $status); the input is in $work/artifacts/: copy it to tests/fuzz/regressions/${name#fuzz_}/ once fixed"
fi
exit $status
