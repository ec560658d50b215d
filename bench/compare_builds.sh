#!/usr/bin/env bash
# Interleaved A/B of two builds of ricochet_bench on the same case: on a shared machine the speed drifts
# by tens of per cent over minutes, so the two builds alternate and the best CPU-time rate of each is kept.
#
#   bench/compare_builds.sh OLD_BUILD NEW_BUILD ROUNDS [ricochet_bench options...]
#
# e.g. a build of an older commit next to this one:
#   git archive 0f135c8 | tar -x -C /tmp/base && cmake -S /tmp/base -B /tmp/base/build -DCMAKE_BUILD_TYPE=Release
#   cmake --build /tmp/base/build -j2 --target ricochet_bench
#   bench/compare_builds.sh /tmp/base/build build 3 --cells 20 --phi 0.45 --collisions 10 --per-particle --no-output
set -euo pipefail
[ $# -ge 3 ] || { sed -n '2,10p' "$0"; exit 2; }
old="$1/bench/ricochet_bench"; new="$2/bench/ricochet_bench"; rounds="$3"; shift 3
for b in "$old" "$new"; do [ -x "$b" ] || { echo "compare_builds: no $b (build it first)"; exit 2; }; done
rate() { "$1" "${@:2}" 2>&1 | sed -n 's/^RESULT.* collisions_per_s=\([^ ]*\).*/\1/p'; }
best_old=0; best_new=0
for r in $(seq "$rounds"); do
  o=$(rate "$old" "$@"); n=$(rate "$new" "$@")
  echo "round $r: old $o new $n collisions per CPU second"
  best_old=$(awk -v a="$best_old" -v b="$o" 'BEGIN { print (b > a ? b : a) }')
  best_new=$(awk -v a="$best_new" -v b="$n" 'BEGIN { print (b > a ? b : a) }')
done
awk -v o="$best_old" -v n="$best_new" 'BEGIN { printf "best: old %.4g new %.4g, new/old %.3f\n", o, n, n / o }'
