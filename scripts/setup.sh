#!/usr/bin/env bash
# One command from a fresh Debian 12 machine (as root) to results: installs the packages,
# builds flexgrip in build/, and runs the whole study on the embedded thesis gripper.
# The report lands in flexgrip-out/report.md.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
./build/app/flexgrip run --out flexgrip-out
