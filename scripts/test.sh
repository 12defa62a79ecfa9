#!/usr/bin/env bash
# The tests: install what is missing, build (library, CLI, tests, benchmarks)
# and run the whole GoogleTest suite through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
cd build
ctest --output-on-failure --parallel "$(nproc)" --timeout 600
