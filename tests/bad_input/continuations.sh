#!/usr/bin/env bash
# The saved-row checks refuse only rows that do not belong to their state: chains of continued runs of every
# kind of state (each run loads the state the one before wrote, its saved events and rows included) must all
# load and run, and `check` must pass the last state of each chain. Pieces of 23000 k + 77 collisions
# (k = 1..6) cross the clock's rebasing; STEP=137 gives short pieces.
# Usage: continuations.sh <ricochet binary> [STEP]     (prints "runs N, refused M"; exit 1 if M > 0)
set -uo pipefail
R=$(realpath "$1")
STEP=${2:-23000}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T"
refused=0 runs=0
chain() {  # NAME INIT-OPTIONS...
    local name=$1
    shift
    "$R" init "$@" -o "$name.xml" >/dev/null || { echo "init $name failed"; refused=$((refused + 1)); return; }
    for k in 1 2 3 4 5 6; do
        "$R" run "$name.xml" --collisions $((STEP * k + 77)) -o "$name.xml" --results r.xml -q 2>err.txt ||
            { echo "$name, piece $k: $(cat err.txt)"; refused=$((refused + 1)); return; }
        runs=$((runs + 1))
    done
    "$R" check "$name.xml" | grep -v ": ok" && refused=$((refused + 1))
}
chain run --cells 3,3,3 --density 0.5 --seed 2
chain sheared --cells 6,3,3 --density 0.5 --alpha 0.9 --shear-rate 1
chain dense --cells 4,4,4 --density 0.9
chain dsmc --dsmc --samples 256 --density 0.5 --alpha 0.9 --shear-rate 1
chain sheared_dense --cells 8,4,4 --density 0.85 --alpha 0.8 --shear-rate 1
chain sheared_lists --cells 8,4,4 --density 0.8 --alpha 0.8 --shear-rate 0.5 --neighbourhood ShearedNeighbourList
chain sheared_neighbour_list --cells 8,4,4 --density 0.8 --alpha 0.8 --shear-rate 0.5 --neighbourhood NeighbourList
chain stencils --cells 6,3,3 --density 0.5 --alpha 0.9 --shear-rate 1 --neighbourhood CellList:stencils=true
chain mixture --cells 3,3,3 --species A:1:1:0.5,B:2:1.2:0.5 --density 0.4
chain dense_mixture --cells 4,4,4 --species A:1:1:0.5,B:2:1.2:0.5 --density 0.8
chain elastic --cells 5,5,5 --density 0.3 --seed 7
chain dilute --cells 4,4,4 --density 0.05 --seed 3
echo "runs $runs, refused $refused"
[ "$refused" -eq 0 ]
