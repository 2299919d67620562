#!/usr/bin/env bash
# Sets up lintel and runs the whole test suite (GoogleTest through ctest).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
ctest --test-dir build --output-on-failure -j"${LINTEL_JOBS:-2}" --timeout 600
