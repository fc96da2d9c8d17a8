#!/usr/bin/env bash
# Installs what is missing, builds with warnings as errors, and runs every test.
# Exits non-zero on any failure. Usage: ./tests/run.sh [ctest args...]
set -euo pipefail
cd "$(dirname "$0")/.."

./deploy/install-deps.sh

jobs=$(nproc)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMQA_WERROR=ON
cmake --build build -j "$jobs"

# Files that killed Fast DDS processes may have left behind in /dev/shm.
fastdds shm clean >/dev/null 2>&1 || true

cd build
ctest --output-on-failure -j "$jobs" --timeout 900 "$@"
