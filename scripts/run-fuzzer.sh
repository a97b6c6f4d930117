#!/usr/bin/env bash
# Builds the libFuzzer target of the study parser with clang (ASan + UBSan, build/fuzz) and runs
# it for SECONDS (default 60) from the seed corpus tests/fuzz/corpus. Fails on any crash,
# sanitizer report, unexpected exception or multi-line error message.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
cmake -S . -B build/fuzz -G Ninja -DFLEXGRIP_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_CXX_COMPILER_LAUNCHER=
cmake --build build/fuzz -j2 --target fuzz_study
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp tests/fuzz/corpus/* "$work/"
export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
./build/fuzz/tests/fuzz/fuzz_study -max_total_time="$seconds" -max_len=16384 -timeout=10 -rss_limit_mb=2048 \
  -dict=tests/fuzz/study.dict -print_final_stats=1 -artifact_prefix="$PWD/build/fuzz/" "$work" 2>&1 | tail -25
echo "run-fuzzer: ${seconds} s without a crash"
