#!/usr/bin/env bash
# Runs one libFuzzer target for SECONDS, or every target with `all`:
#   scripts/fuzz.sh fuzz_model 60
#   scripts/fuzz.sh all 20
# Builds build-san/ (clang 14, ASan + UBSan, coverage; see scripts/sanitize.sh)
# when needed. Each target starts from its seeds in fuzz/corpus/TARGET plus
# what earlier runs here found (build-san/fuzz-corpus/TARGET). A crash, hang,
# leak or out-of-memory is saved under build-san/fuzz-findings/TARGET/ and
# makes the script fail; the last line per target is its summary
# (executions, coverage edges, corpus size).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -ne 2 ]; then
  echo "usage: scripts/fuzz.sh TARGET|all SECONDS" >&2
  exit 2
fi
target=$1
seconds=$2
build=build-san
targets=(fuzz_model fuzz_matrix fuzz_setup fuzz_manifest fuzz_display_profile
         fuzz_progress fuzz_npy fuzz_tclcalib fuzz_opencv_calibration
         fuzz_image fuzz_sofast)
if [ "$target" = all ]; then
  run=("${targets[@]}")
else
  run=("$target")
fi
scripts/sanitize.sh --configure-only
cmake --build "$build" --parallel "$(nproc)" --target "${run[@]}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
status=0
for t in "${run[@]}"; do
  dict=()
  case $t in
    fuzz_model) dict=(-dict=fuzz/dict/model.dict) ;;
    fuzz_setup|fuzz_manifest|fuzz_display_profile|fuzz_progress)
      dict=(-dict=fuzz/dict/json.dict) ;;
  esac
  work="$build/fuzz-corpus/$t"
  findings="$build/fuzz-findings/$t"
  mkdir -p "$work" "$findings"
  log="$build/fuzz-$t.log"
  rc=0
  "$build/fuzz/$t" ${dict[@]+"${dict[@]}"} -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len=65536 -seed=1 -print_final_stats=1 \
    -artifact_prefix="$findings/" "$work" "fuzz/corpus/$t" >"$log" 2>&1 || rc=$?
  if [ $rc -eq 0 ]; then
    result=ok
  elif [ $rc -eq 77 ]; then
    result="skipped (no ../shared/data)"
  else
    result=FOUND
    status=1
    tail -40 "$log" >&2
  fi
  runs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | awk '{print $2}')
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | awk '{print $2}')
  corpus=$(find "$work" -type f | wc -l)
  echo "$t: $result, ${runs:-?} executions in ${seconds} s, ${cov:-?} edges, $corpus new inputs kept"
done
exit $status
