#!/usr/bin/env bash
# A sheared run straight from the lattice, as a new user would start one: the study's box at nσ³ = 0.9,
# α = 0.4 (N = 7200). The plain run's averages include the start-up and are flagged; --equilibrate auto finds
# the start-up in the outputs' own time series and leaves it out; the TimeSeries output writes T(t), p(t) and
# P_xy(t) as CSV, and `ricochet plot` draws them. About 10 s.
# Usage: examples/stationarity/run.sh [BUILD_DIR]   (default: build)
set -euo pipefail
cd "$(dirname "$0")"
R=${1:-../../build}/apps/ricochet
[ -x "$R" ] || R=$(cd ../.. && pwd)/${1:-build}/apps/ricochet
"$R" init --cells 72,5,5 --density 0.9 --alpha 0.4 --shear-rate 1 --seed 1 -o start.xml.gz
echo "--- averaged from the start (flagged: it includes the start-up)"
"$R" run start.xml.gz --collisions 1000000 --results plain.results.xml 2>/dev/null
echo "--- with --equilibrate auto (the published viscosity is 0.643)"
"$R" run start.xml.gz --collisions 1000000 --equilibrate auto --add-output TimeSeries:file=timeseries.csv \
    -o end.xml.gz 2>/dev/null
"$R" plot timeseries.csv
