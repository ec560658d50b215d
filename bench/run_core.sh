#!/usr/bin/env bash
# Standard performance cases of the core (elastic hard spheres, packing fraction 0.45, n sigma^3 = 0.8594):
#   N = 32000 (FCC 20^3): the headline rate, best of 3;
#   N = 10976, 97556, 1000188 (FCC 14^3, 29^3, 63^3): cost per collision against N (O(N) check) and
#   peak memory per particle;
#   memory_latency: ns per random cache-line load by working-set size (why the cost grows with N).
# Rates are per CPU second of the benchmark process (see bench/ricochet_bench.cpp). Ids are shuffled
# (--order shuffled, the default), which is what a long run looks like. Takes a few minutes.
# usage: bench/run_core.sh [path/to/ricochet_bench]   (default build/bench/ricochet_bench)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bench="${1:-$root/build/bench/ricochet_bench}"
echo "## N = 32000, phi = 0.45 (best of 3)"
"$bench" --cells 20 --phi 0.45 --equilibrate 5 --collisions 10 --per-particle --repeat 3 --no-output
echo "## same, with the Thermo output (as 'ricochet run' has by default)"
"$bench" --cells 20 --phi 0.45 --equilibrate 5 --collisions 10 --per-particle --repeat 1
echo "## scaling: N = 10976, 97556, 1000188"
"$bench" --cells 14 --phi 0.45 --equilibrate 5 --collisions 10 --per-particle --repeat 3 --no-output
"$bench" --cells 29 --phi 0.45 --equilibrate 2 --collisions 3 --per-particle --repeat 2 --no-output
# 8 collisions per particle melt the lattice and let its lists outgrow the rows sized for the lattice (one
# growth), so the peak memory is that of a liquid. The rows grow when a list needs one more entry than they
# hold, which at N = 10^6 happens after 3-8 collisions per particle (after 3: 271 against 292 B/particle).
"$bench" --cells 63 --phi 0.45 --equilibrate 8 --collisions 1 --per-particle --repeat 1 --no-output
echo "## what a random cache-line load costs by working-set size (the floor under the cost at large N)"
"$(dirname "$bench")/memory_latency" --max-mib 256
