#!/usr/bin/env bash
# Instructions (and, with --branches, mispredicted conditional branches as valgrind models them) per collision
# in Scheduler::run, counted by callgrind: a measure of the work per collision that does not drift with the
# load of a shared machine, where rates differ by 2x from minute to minute. The start-up (lattice, lists,
# first predictions) is left out; the equilibration and the timed collisions are counted. Needs valgrind
# (apt-get install valgrind); takes about a minute at the default N = 32 000.
#
#   bench/instructions.sh [--branches] [path/to/ricochet_bench] [ricochet_bench options...]
#   bench/instructions.sh build/bench/ricochet_bench --cells 20 --phi 0.45 --equilibrate 1 --collisions 10 --per-particle
set -euo pipefail
branches=no
if [ "${1:-}" = "--branches" ]; then branches=yes; shift; fi
root="$(cd "$(dirname "$0")/.." && pwd)"
bench="${1:-$root/build/bench/ricochet_bench}"; [ $# -gt 0 ] && shift
[ $# -gt 0 ] || set -- --cells 20 --phi 0.45 --equilibrate 1 --collisions 10 --per-particle
command -v valgrind > /dev/null || { echo "instructions.sh: needs valgrind (apt-get install valgrind)"; exit 2; }
[ -x "$bench" ] || { echo "instructions.sh: no $bench (build it first)"; exit 2; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
valgrind --tool=callgrind --branch-sim="$branches" --callgrind-out-file="$work/out" "$bench" "$@" --repeat 1 --no-output \
    > "$work/log" 2>&1 || { cat "$work/log"; exit 1; }
grep '^RESULT' "$work/log"
# Collisions counted: the equilibration's and the timed run's (both inside Scheduler::run), as printed.
total=$(awk '/^# equilibrated/ { t += $3 } /^run [0-9]+:/ { t += $3 } END { printf "%d", t }' "$work/log")
show=Ir; [ "$branches" = yes ] && show=Ir,Bcm
callgrind_annotate --inclusive=yes --show="$show" "$work/out" 2>/dev/null | grep -m1 'Scheduler::run' | awk -v total="$total" -v b="$branches" '{
    gsub(",", "", $1); printf "Scheduler::run: %.0f instructions, %.0f per collision (%d collisions)\n", $1, $1 / total, total
    if (b == "yes") { gsub(",", "", $3); printf "mispredicted conditional branches (valgrind model): %.1f per collision\n", $3 / total } }'
