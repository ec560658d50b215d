#!/usr/bin/env bash
# Negative counts and seeds are refused (the option parser would otherwise wrap them to 2^64 - n).
set -euo pipefail
ricochet="$1"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$ricochet" init --cells 3,3,3 -o "$tmp/s.xml" >/dev/null
expect2() { set +e; "$@" 2>"$tmp/err"; local rc=$?; set -e; [ "$rc" -eq 2 ] || { echo "expected exit 2 from: $*, got $rc"; exit 1; }; [ "$(wc -l < "$tmp/err")" -eq 1 ] || { echo "expected one line: $(cat "$tmp/err")"; exit 1; }; }
expect2 "$ricochet" run "$tmp/s.xml" --collisions -5
expect2 "$ricochet" run "$tmp/s.xml" --collisions 0
expect2 "$ricochet" run "$tmp/s.xml" --collisions 10 --seed -1
expect2 "$ricochet" run "$tmp/s.xml" --collisions 10 --snapshot-every-collisions -3
expect2 "$ricochet" init -o "$tmp/t.xml" --seed -1
expect2 "$ricochet" init -o "$tmp/t.xml" --dsmc --samples 100 --seed -7
echo ok
