# Shared by the command-line tests (tests/cli/*.sh): sourced, not run.

fail() { echo "FAIL: $*" >&2; exit 1; }

# enter_scratch: a new temporary folder as the working directory, removed when the script exits (sets T).
enter_scratch() {
    T=$(mktemp -d)
    trap 'rm -rf "$T"' EXIT
    cd "$T"
}

# expect STATUS DESCRIPTION WORD... -- command...: that exit status within 60 s, one line on stderr naming
# every WORD.
expect() {
    local status=$1
    shift
    REFUSED_STATUS=$status refused "$@"
}

# refused DESCRIPTION WORD... -- command...: exit status 3, one line on stderr naming every WORD.
refused() {
    local what=$1 got=0 words=()
    shift
    while [ "$1" != "--" ]; do words+=("$1"); shift; done
    shift
    timeout 60 "$@" >out.txt 2>err.txt || got=$?
    local status=${REFUSED_STATUS:-3}  # 3, a bad input file; REFUSED_STATUS=2 for a mistake on the command line
    [ "$got" -eq "$status" ] || { cat out.txt err.txt >&2; fail "$what: exit status $got, expected $status"; }
    [ "$(wc -l <err.txt)" -eq 1 ] || { cat err.txt >&2; fail "$what: not a one-line error"; }
    for w in "${words[@]}"; do grep -qF -- "$w" err.txt || { cat err.txt >&2; fail "$what: the message does not name '$w'"; }; done
}

# install_ricochet BUILT_PROGRAM PREFIX: `cmake --install` of the build tree that holds the program under test;
# sets R to the installed program.
install_ricochet() {
    local build
    build=$(dirname "$1")
    while [ ! -f "$build/CMakeCache.txt" ]; do
        [ "$build" != / ] || fail "no CMake build tree above $1"
        build=$(dirname "$build")
    done
    cmake --install "$build" --prefix "$2" >install.log || { cat install.log; fail "cmake --install"; }
    R=$2/bin/ricochet
}

# build_example_plugin SOURCE_DIR PREFIX DIR: examples/plugins/pair_separation built in DIR against the
# installation in PREFIX only; sets LIB to the library.
build_example_plugin() {
    cmake -S "$1/examples/plugins/pair_separation" -B "$3" -DCMAKE_PREFIX_PATH="$2" >configure.log 2>&1 ||
        { cat configure.log; fail "configuring the example"; }
    cmake --build "$3" >build.log 2>&1 || { cat build.log; fail "building the example"; }
    LIB=$3/libpair_separation.so
    [ -f "$LIB" ] || fail "the example did not produce libpair_separation.so"
}
