#!/usr/bin/env bash
# The tests: install what is missing, build (library, CLI, tests, benchmarks)
# and run the whole GoogleTest suite through ctest; then the same suite
# under AddressSanitizer + UndefinedBehaviorSanitizer (scripts/sanitize.sh)
# and every fuzz target for a short fixed time (scripts/fuzz.sh all 20).
# MESOSCAN_SKIP_SANITIZERS=1 stops after the first suite (a quick local run).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
(cd build && ctest --output-on-failure --parallel "$(nproc)" --timeout 600)
if [ "${MESOSCAN_SKIP_SANITIZERS:-0}" = 1 ]; then exit 0; fi
start=$SECONDS
scripts/sanitize.sh
echo "sanitizer build and suite: $((SECONDS - start)) s"
start=$SECONDS
scripts/fuzz.sh all "${MESOSCAN_FUZZ_SECONDS:-20}"
echo "fuzz targets: $((SECONDS - start)) s"
