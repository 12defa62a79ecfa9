#!/usr/bin/env bash
# The demo: install what is missing, build, simulate and recover a scan.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
build/src/mesoscan/cli/mesoscan demo "$@"
