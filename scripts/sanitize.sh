#!/usr/bin/env bash
# The whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer
# (clang 14), in build-san/; the same build holds the libFuzzer targets
# (scripts/fuzz.sh). Any report fails the test that caused it. With
# --configure-only it only makes sure build-san/ is configured.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-san
if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -G Ninja \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
    -DMESOSCAN_BUILD_BENCHMARKS=OFF \
    -DMESOSCAN_BUILD_FUZZERS=ON
fi
if [ "${1:-}" = --configure-only ]; then exit 0; fi
cmake --build "$build" --parallel "$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
cd "$build"
ctest --output-on-failure --parallel "$(nproc)" --timeout 1200
