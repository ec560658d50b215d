#!/usr/bin/env bash
# Elastic hard spheres, N = 1372, n sigma^3 = 0.5: equilibrate, then a production run with a results file.
# Expected: Z close to the Kolafa-Labik-Malijevsky value 3.2695, mean free time 0.1302.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
ricochet="${RICOCHET:-$here/../../build/apps/ricochet}"
out="${OUT:-$here/out}"
mkdir -p "$out"
"$ricochet" run "$here/start.xml.gz" --collisions 100000 -o "$out/equilibrated.xml.gz" --quiet
"$ricochet" run "$out/equilibrated.xml.gz" --collisions 400000 -o "$out/end.xml.gz" --summary "$out/summary.json"
echo "results: $out/end.results.xml and $out/summary.json (reference: Z = 3.2695, mean free time = 0.1302)"
