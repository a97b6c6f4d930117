#!/usr/bin/env bash
# Builds the libFuzzer targets of the parsers with clang (ASan + UBSan, build/fuzz) and runs each
# from its seed corpus tests/fuzz/corpus/TARGET: the study (TOML and YAML) for half of SECONDS
# (default 60), the dataset JSON, the creep-fit CSV and the command-line lists for a sixth each.
# Fails on any crash, sanitizer report, unexpected exception or multi-line error message.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
cmake -S . -B build/fuzz -G Ninja -DFLEXGRIP_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_CXX_COMPILER_LAUNCHER= >/dev/null
cmake --build build/fuzz -j2 --target fuzz_study fuzz_dataset fuzz_curve fuzz_lists
export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
fuzz() {  # TARGET SECONDS [libFuzzer options]
  local target="$1" time="$2"
  shift 2
  local work
  work="$(mktemp -d)"
  cp "tests/fuzz/corpus/$target/"* "$work/"
  echo "run-fuzzer: fuzz_$target for $time s"
  if ! ./build/fuzz/tests/fuzz/"fuzz_$target" -max_total_time="$time" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$PWD/build/fuzz/$target-" "$@" "$work" >"$work.log" 2>&1; then
    tail -40 "$work.log"
    echo "run-fuzzer: fuzz_$target FAILED (the input is in build/fuzz/$target-*)"
    rm -rf "$work" "$work.log"
    exit 1
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|^#[0-9]+.*DONE" "$work.log" || true
  rm -rf "$work" "$work.log"
}
half=$((seconds / 2))
sixth=$(((seconds + 5) / 6))
fuzz study "$half" -max_len=16384 -dict=tests/fuzz/study.dict
fuzz dataset "$sixth" -max_len=8192
fuzz curve "$sixth" -max_len=4096
fuzz lists "$sixth" -max_len=512
echo "run-fuzzer: every target ran without a finding (${seconds} s in all)"
