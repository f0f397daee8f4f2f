#!/bin/bash
# SPDX-License-Identifier: BSD-3-Clause
# A short, bounded fuzz run of every text parser and the OpenIGTLink frame parser (ctest: fuzz_parsers). Builds the libFuzzer
# targets with clang (once; incremental afterwards), seeds each with the fixtures, and fails
# on any crash, sanitizer report or leak.
#   run_fuzzers.sh SOURCE_DIR BUILD_DIR SECONDS_PER_TARGET
set -euo pipefail
src=$1 build=$2 seconds=${3:-10}
command -v clang++ > /dev/null || { echo "run_fuzzers: clang++ is not installed (packaging/setup.sh installs it)" >&2; exit 1; }
if [ ! -f "$build/build.ninja" ]; then
    cmake -S "$src/tests/fuzz" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$build.configure.log" 2>&1 \
        || { cat "$build.configure.log" >&2; exit 1; }
fi
cmake --build "$build" > "$build.build.log" 2>&1 || { cat "$build.build.log" >&2; exit 1; }

seeds="$src/tests/data"
declare -A corpus=(
    [json]="$seeds/anatomy/*.mrk.json $seeds/profiles/*.json"
    [markups]="$seeds/anatomy/*.mrk.json"
    [fcsv]="$seeds/anatomy/*.fcsv"
    [csv]="$seeds/landmarks/*.csv $src/resources/landmarks/*.csv"
    [declaredsizes]="$seeds/anatomy/*.vtk $seeds/anatomy/*.vtp $seeds/anatomy/*.ply"
    [imageheader]="$seeds/photos/*"
    [igtl]="$seeds/igtl/*.igtl"
    [profile]="$seeds/profiles/*.json $src/resources/profiles/*.json"
    [pump]="$src/tests/fuzz/seeds/pump/*"
    [combinedapi]="$src/tests/fuzz/seeds/combinedapi/*"
    [sessionrows]="$src/tests/fuzz/seeds/sessionrows/*"
)
status=0
for name in json markups fcsv csv declaredsizes imageheader igtl profile pump combinedapi sessionrows; do
    work=$(mktemp -d)
    # shellcheck disable=SC2086 # the globs are meant to expand
    cp ${corpus[$name]} "$work/" 2> /dev/null || true
    if "$build/fuzz_$name" "$work" -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 \
        -print_final_stats=1 > "$work.log" 2>&1; then
        echo "fuzz_$name: $(grep -o 'stat::number_of_executed_units: [0-9]*' "$work.log" | cut -d' ' -f2) runs, no crash"
    else
        echo "fuzz_$name: FAILED" >&2
        tail -40 "$work.log" >&2
        status=1
    fi
    rm -rf "$work" "$work.log"
done
exit $status
