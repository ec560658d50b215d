#!/usr/bin/env bash
# Two builds of ricochet_bench run at the same time, one per core, on the same case; the cores alternate each
# round. On a shared machine whose speed drifts by 2x within minutes, both runs of a round see the same
# moment, so the ratio NEW/OLD of a round is far steadier than either rate; the median of the ratios and its
# quartiles are printed (an A/A run of this script: median 1.000, quartiles 0.98-1.01). Needs 2 cores.
# Where the two cores themselves run at different speeds (seen on a shared VM: up to 1.5x), the ratios alternate
# with the cores; so each pair of rounds, which swaps them, is also reduced to its geometric mean, and the
# median of those is printed too: that figure cancels a steady difference between the cores.
#
#   bench/side_by_side.sh OLD_BUILD NEW_BUILD ROUNDS [ricochet_bench options...]
#   bench/side_by_side.sh /tmp/base/build build 12 --cells 20 --phi 0.45 --collisions 10 --per-particle --repeat 2 --no-output
#
# Each build's benchmark finds its own libricochet_core.so (RUNPATH), so keep both build trees as they are
# while it runs. See bench/compare_builds.sh for the sequential, best-of form. OLD_ENV and NEW_ENV, if set,
# are put in the environment of each side: one build against itself on two vector paths is
#   OLD_ENV=RICOCHET_SIMD=off NEW_ENV=RICOCHET_SIMD=avx2 bench/side_by_side.sh build build 12 --cells 20 ...
set -euo pipefail
[ $# -ge 3 ] || { sed -n '2,16p' "$0"; exit 2; }
old="$1/bench/ricochet_bench"; new="$2/bench/ricochet_bench"; rounds="$3"; shift 3
for b in "$old" "$new"; do [ -x "$b" ] || { echo "side_by_side: no $b (build it first)"; exit 2; }; done
command -v taskset > /dev/null || { echo "side_by_side: needs taskset (util-linux)"; exit 2; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
rate() { sed -n 's/^RESULT.* collisions_per_s=\([^ ]*\).*/\1/p' "$1"; }
for r in $(seq "$rounds"); do
  a=$(( r % 2 )); b=$(( 1 - a ))
  env ${OLD_ENV:-} taskset -c "$a" "$old" "$@" > "$work/old" 2>&1 &
  env ${NEW_ENV:-} taskset -c "$b" "$new" "$@" > "$work/new" 2>&1 &
  wait
  o=$(rate "$work/old"); n=$(rate "$work/new")
  [ -n "$o" ] && [ -n "$n" ] || { echo "side_by_side: a run gave no RESULT line:"; cat "$work/old" "$work/new"; exit 1; }
  echo "round $r: old $o new $n new/old $(awk -v o="$o" -v n="$n" 'BEGIN { printf "%.3f", n / o }')"
  awk -v o="$o" -v n="$n" 'BEGIN { print n / o }' >> "$work/ratios"
done
sort -g "$work/ratios" | awk '{ x[NR] = $1 } END {
  upper = int(3 * NR / 4); if (upper < 1) upper = 1
  printf "new/old: median %.3f, quartiles %.3f-%.3f (%d rounds)\n", x[int((NR + 1) / 2)], x[int(NR / 4) + 1], x[upper], NR }'
awk 'NR % 2 == 1 { a = $1 } NR % 2 == 0 { print sqrt(a * $1) }' "$work/ratios" | sort -g | awk '{ x[NR] = $1 } END {
  if (NR == 0) exit
  upper = int(3 * NR / 4); if (upper < 1) upper = 1
  printf "new/old, pairs of rounds with the cores swapped: median %.3f, quartiles %.3f-%.3f (%d pairs)\n",
         x[int((NR + 1) / 2)], x[int(NR / 4) + 1], x[upper], NR }'
