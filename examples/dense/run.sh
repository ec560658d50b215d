#!/usr/bin/env bash
# Dense elastic hard spheres, N = 4000, n sigma^3 = 0.8 (packing fraction 0.419): `init` picks the
# NeighbourList neighbourhood here (about 1.5-2x faster than cell lists at this density, doc/performance.md).
# Expected: Z close to the Kolafa-Labik-Malijevsky value 7.770.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
ricochet="${RICOCHET:-$here/../../build/apps/ricochet}"
out="${OUT:-$here/out}"
mkdir -p "$out"
"$ricochet" init --cells 10,10,10 --density 0.8 --seed 3 -o "$out/start.xml.gz"
"$ricochet" info "$out/start.xml.gz" | grep neighbourhood
"$ricochet" run "$out/start.xml.gz" --collisions 600000 -o "$out/melted.xml.gz" --quiet
"$ricochet" run "$out/melted.xml.gz" --collisions 2000000 -o "$out/end.xml.gz" --summary "$out/summary.json"
echo "results: $out/end.results.xml and $out/summary.json (reference: Z = 7.770)"
