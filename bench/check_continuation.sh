#!/usr/bin/env bash
# Bit-identical continuation (hard constraint of the fast paths): a run split in two must write the same
# final state as the uninterrupted run, for collision and for time stops, at two densities.
# usage: bench/check_continuation.sh [path/to/ricochet]   (default build/apps/ricochet)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-$root/build/apps/ricochet}"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
cd "$dir"
status=0
check() {  # name, init args..., then "--" and the run split
    local name="$1" cells="$2" density="$3"
    "$bin" init --cells "$cells" --density "$density" --seed 1 -o s.xml.gz >/dev/null
    "$bin" run s.xml.gz -q --collisions 200000 -o a.xml.gz
    "$bin" run s.xml.gz -q --collisions 100000 -o b.xml.gz
    "$bin" run b.xml.gz -q --collisions 100000 -o c.xml.gz
    if cmp -s a.xml.gz c.xml.gz; then echo "ok   $name collisions"; else echo "FAIL $name collisions"; status=1; fi
    "$bin" run s.xml.gz -q --time 20 -o a.xml.gz
    "$bin" run s.xml.gz -q --time 7.5 -o b.xml.gz
    "$bin" run b.xml.gz -q --time 20 -o c.xml.gz
    if cmp -s a.xml.gz c.xml.gz; then echo "ok   $name time"; else echo "FAIL $name time"; status=1; fi
}
check "7x7x7 n=0.5" 7,7,7 0.5
check "8x8x8 n=0.8594" 8,8,8 0.8594
exit $status
