#!/usr/bin/env bash
# Fuzzes the state loader for a bounded time (ctest label `fuzz`): builds tests/fuzz/ with clang (libFuzzer,
# AddressSanitizer with leak detection, UndefinedBehaviorSanitizer) in BUILD_DIR, seeds it with the examples'
# states, a few generated states and the bad-input corpus, and runs it. Any crash, leak, sanitizer report,
# unexpected exception or input taking over 10 s fails the test; the input is kept in BUILD_DIR/findings/.
# Usage: run.sh <ricochet binary> <source dir> [BUILD_DIR]     (RICOCHET_FUZZ_SECONDS, default 60)
# Skipped (exit 0 with a message) when no clang with -fsanitize=fuzzer is installed.
set -euo pipefail
R=$1
SRC=$(cd "$2" && pwd)
BUILD=${3:-$PWD/fuzz-build}
SECONDS_TO_RUN=${RICOCHET_FUZZ_SECONDS:-60}
JOBS=${RICOCHET_FUZZ_BUILD_JOBS:-2}
CXX_FUZZ=${RICOCHET_FUZZ_CXX:-clang++}

if ! command -v "$CXX_FUZZ" >/dev/null ||
   ! echo 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }' |
     "$CXX_FUZZ" -x c++ -fsanitize=fuzzer,address,undefined -o /dev/null - 2>/dev/null; then
    echo "fuzz: no $CXX_FUZZ with -fsanitize=fuzzer here; skipped (install clang)"
    exit 0
fi

mkdir -p "$BUILD"
cmake -S "$SRC/tests/fuzz" -B "$BUILD" -DCMAKE_CXX_COMPILER="$CXX_FUZZ" -DCMAKE_BUILD_TYPE=None >/dev/null
cmake --build "$BUILD" -j"$JOBS" >"$BUILD/build.log" 2>&1 || { tail -30 "$BUILD/build.log"; exit 1; }

# Seeds: a state of each kind (new, run, sheared, DSMC, mixture; with the saved rows of every neighbourhood),
# the examples' inputs, the bad-input corpus (its gen_* files: every event kind and neighbourhood row broken).
SEEDS=$BUILD/seeds
CORPUS=$BUILD/corpus
rm -rf "$SEEDS"
mkdir -p "$SEEDS" "$CORPUS" "$BUILD/findings"
"$R" init --cells 3,3,3 --density 0.5 --seed 1 -o "$SEEDS/new.xml" >/dev/null
"$R" run "$SEEDS/new.xml" --collisions 300 -o "$SEEDS/running.xml" --results "$SEEDS/r.results" -q
"$R" init --cells 8,3,3 --density 0.7 --alpha 0.7 --shear-rate 1 --seed 2 -o "$SEEDS/sheared.xml" >/dev/null
"$R" run "$SEEDS/sheared.xml" --collisions 300 -o "$SEEDS/sheared_running.xml" --results "$SEEDS/r.results" -q
"$R" init --dsmc --samples 40 --density 0.9 --alpha 0.4 --shear-rate 1 -o "$SEEDS/dsmc.xml" >/dev/null
"$R" run "$SEEDS/dsmc.xml" --collisions 100 -o "$SEEDS/dsmc_running.xml" --results "$SEEDS/r.results" -q
"$R" init --cells 3,3,3 --species A:1:1:0.5,B:2:1.2:0.5 --density 0.4 -o "$SEEDS/mixture.xml" >/dev/null
# Saved events and neighbourhood rows of every neighbourhood that saves them (<Cells>, <Centres>), sheared too.
"$R" init --cells 3,3,3 --density 0.9 --seed 4 -o "$SEEDS/lists.xml" >/dev/null
"$R" run "$SEEDS/lists.xml" --collisions 300 -o "$SEEDS/lists_running.xml" --results "$SEEDS/r.results" -q
"$R" init --cells 3,3,3 --density 0.8 --alpha 0.9 --shear-rate 1 --neighbourhood ShearedNeighbourList -o "$SEEDS/sheared_lists.xml" >/dev/null
"$R" run "$SEEDS/sheared_lists.xml" --collisions 300 -o "$SEEDS/sheared_lists_running.xml" --results "$SEEDS/r.results" -q
"$R" init --cells 6,3,3 --density 0.5 --alpha 0.9 --shear-rate 1 --neighbourhood CellList:stencils=true -o "$SEEDS/stencils.xml" >/dev/null
"$R" run "$SEEDS/stencils.xml" --collisions 300 -o "$SEEDS/stencils_running.xml" --results "$SEEDS/r.results" -q
rm -f "$SEEDS"/r.results*
find "$SRC/examples" -name '*.xml' -o -name '*.xml.gz' | head -20 | while read -r f; do cp "$f" "$SEEDS/example_$(basename "$f")"; done
cp "$SRC"/tests/bad_input/*.xml "$SRC"/tests/bad_input/*.xml.gz "$SEEDS/"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
LOG=$BUILD/fuzz.log
rc=0
"$BUILD/fuzz_load_state" "$CORPUS" "$SEEDS" -max_total_time="$SECONDS_TO_RUN" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 -dict="$SRC/tests/fuzz/state.dict" -artifact_prefix="$BUILD/findings/" -print_final_stats=1 \
    >"$LOG" 2>&1 || rc=$?
grep -E "^(INFO: seed|#[0-9]+ *DONE|stat::number_of_executed_units|stat::peak_rss_mb|stat::new_units_added)" "$LOG" || true
if [ "$rc" -ne 0 ] || grep -qE "ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:|fuzz: unexpected" "$LOG"; then
    grep -E -A30 "ERROR:|runtime error:|fuzz: unexpected|Test unit written" "$LOG" | head -60
    echo "FAIL: the fuzzer found a problem (exit $rc); the input is in $BUILD/findings/"
    exit 1
fi
echo "fuzz: ${SECONDS_TO_RUN} s, no findings ($(grep -o 'stat::number_of_executed_units: [0-9]*' "$LOG" | grep -o '[0-9]*$') executions)"
