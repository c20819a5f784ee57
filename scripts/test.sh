#!/usr/bin/env bash
# Runs the whole test suite on the build in build/ (scripts/setup.sh makes it).
set -euo pipefail
cd "$(dirname "$0")/../build"
ctest --output-on-failure -j"$(nproc)"
