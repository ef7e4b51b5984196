#!/usr/bin/env bash
# README's second command: any missing set-up and build, then the quick test suite.
# Pass "long" to run the long studies instead: scripts/run_tests.sh long
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
ctest --test-dir build -L "${1:-quick}" -j "$(nproc)" --output-on-failure
