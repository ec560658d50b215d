#!/usr/bin/env bash
# The speed figures of the sheared reference case (doc/performance.md, "Current figures"):
#   1. ricochet_bench on the reference state (N = 7200, 14.4:1:1 box, n sigma^3 = 0.9, alpha = 0.4,
#      gamma_dot = 1), with the Shear output, best of 3 CPU-time rates;
#   2. `ricochet run` of 10^6 collisions from a steady state: the run's own collisions_per_second;
#   3. the Lees-Edwards boundary against the periodic box at the same N and density (elastic, no output).
# The machine is shared: run it when it is quiet, and compare builds with bench/compare_builds.sh.
# usage: bench/run_sheared.sh [BUILD_DIR]   (default build)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
bench="$build/bench/ricochet_bench" ricochet="$build/apps/ricochet"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
rate() { sed -n 's/^RESULT.* collisions_per_s=\([^ ]*\).*/\1/p'; }
echo "## 1. reference state, ricochet_bench (CPU rate, best of 3)"
"$bench" --cells 72,5,5 --density 0.9 --alpha 0.4 --shear-rate 1 --equilibrate 150 --collisions 140 --per-particle \
  --repeat 3 | grep -E '^(#|run|RESULT)'
echo "## 2. ricochet run, 10^6 collisions from a steady state"
"$ricochet" init --cells 72,5,5 --density 0.9 --alpha 0.4 --shear-rate 1 --seed 7 -o "$tmp/start.xml.gz" > /dev/null
"$ricochet" run "$tmp/start.xml.gz" --collisions 1000000 -o "$tmp/steady.xml.gz" --quiet
for round in 1 2 3; do
  "$ricochet" run "$tmp/steady.xml.gz" --collisions 1000000 -o "$tmp/end.xml.gz" --summary "$tmp/s.json" --quiet
  python3 -c "import json, sys; d = json.load(open(sys.argv[1])); print(f'round $round: {d[\"collisions_per_second\"] / 1e6:.3f} M collisions/s')" "$tmp/s.json"
done
echo "## 3. Lees-Edwards against periodic (elastic, N = 7200, n sigma^3 = 0.9, no output; CPU rates)"
for shear in 0 1; do
  r=$("$bench" --cells 72,5,5 --density 0.9 --shear-rate $shear --equilibrate 20 --collisions 40 --per-particle \
      --no-output --repeat 2 | rate)
  echo "shear rate $shear: $r collisions/s"
done
