#!/usr/bin/env bash
# Builds flexgrip (Release, build/) and runs the whole test suite with CTest on 2 cores.
# Exits non-zero when a test fails. Needs the packages of scripts/install-deps.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
ctest --test-dir build --output-on-failure -j2
