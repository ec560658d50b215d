#!/usr/bin/env bash
# Builds and runs the whole test suite (unit, integration, physics validation). CI calls exactly this.
# Extra arguments go to ctest, e.g. `scripts/test.sh -L validation`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
cd build
ctest --output-on-failure -j"$(nproc)" --timeout 1800 "$@"
