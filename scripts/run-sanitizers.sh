#!/usr/bin/env bash
# Builds the test suite with AddressSanitizer and UndefinedBehaviorSanitizer (preset "asan",
# build/asan) and runs it; any sanitizer report fails the run. The slowest 3-D cases are
# skipped by default (pass ALL=1 to include them).
set -euo pipefail
cd "$(dirname "$0")/.."
export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export LSAN_OPTIONS="suppressions=$(pwd)/scripts/lsan.supp"
export FLEXGRIP_SOAK="${FLEXGRIP_SOAK:-40}"  # the soak's random studies: 40 instrumented (200 in the plain suite)
cmake --preset asan
cmake --build --preset asan
if [ "${ALL:-0}" = 1 ]; then
  ctest --test-dir build/asan -j2 --output-on-failure
else
  ctest --test-dir build/asan -j2 --output-on-failure -E "Narrow3D|Verify|Leaf3D|Refinement|Fillet|KinsolCorrector|3D"
fi
