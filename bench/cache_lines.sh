#!/usr/bin/env bash
# Cache lines per collision that Scheduler::run needs from beyond each level of a modelled cache: valgrind's
# cache model (callgrind --cache-sim), with a 48 KiB L1 and a last level of LL_KIB (default 2048: this
# machine's L2; 8192 stands for its L3, beyond which lines come from DRAM). The model has no prefetches, so
# these are the lines a collision reads or writes, not the ones it waits for: what sets the cost at large N
# (doc/performance.md, "Where the time goes"). Like bench/instructions.sh it does not drift with the load of
# a shared machine. Needs valgrind; about a minute at N = 32 000, ~7 minutes at 10^6.
#
#   bench/cache_lines.sh [path/to/ricochet_bench] [ricochet_bench options...]
#   LL_KIB=8192 bench/cache_lines.sh build/bench/ricochet_bench --cells 63 --phi 0.45 --equilibrate 1 --collisions 1 --per-particle
set -euo pipefail
case "${1:-}" in -h|--help) sed -n '2,10p' "$0"; exit 0 ;; esac
root="$(cd "$(dirname "$0")/.." && pwd)"
bench="${1:-$root/build/bench/ricochet_bench}"; [ $# -gt 0 ] && shift
[ $# -gt 0 ] || set -- --cells 20 --phi 0.45 --equilibrate 1 --collisions 10 --per-particle
ll_kib="${LL_KIB:-2048}"
command -v valgrind > /dev/null || { echo "cache_lines.sh: needs valgrind (apt-get install valgrind)"; exit 2; }
[ -x "$bench" ] || { echo "cache_lines.sh: no $bench (build it first)"; exit 2; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
valgrind --tool=callgrind --cache-sim=yes --D1=49152,12,64 --LL=$((ll_kib * 1024)),16,64 \
    --toggle-collect='ricochet::Scheduler::run*' --callgrind-out-file="$work/out" "$bench" "$@" --repeat 1 --no-output \
    > "$work/log" 2>&1 || { cat "$work/log"; exit 1; }
grep '^RESULT' "$work/log"
# Collisions counted: the equilibration's and the timed run's (both inside Scheduler::run), as printed.
total=$(awk '/^# equilibrated/ { t += $3 } /^run [0-9]+:/ { t += $3 } END { printf "%d", t }' "$work/log")
# The summary line of the collected events: Ir Dr Dw I1mr D1mr D1mw ILmr DLmr DLmw.
awk -v total="$total" -v ll="$ll_kib" '/Collected :/ {
    printf "lines per collision (%d collisions): beyond L1 (48 KiB) %.1f, beyond the last level (%d KiB) %.1f\n",
           total, ($(NF-4) + $(NF-3)) / total, ll, ($(NF-1) + $NF) / total }' "$work/log"
