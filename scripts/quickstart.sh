#!/usr/bin/env bash
# One command from a fresh machine: install what is missing, build, and run the bundled example.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
bash examples/shear/run.sh
