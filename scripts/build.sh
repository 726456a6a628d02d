#!/usr/bin/env bash
# Configure and build Gyre (Release) in ./build. Re-running only rebuilds
# what changed.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${GYRE_JOBS:-$(nproc)}
cmake -S . -B build -DCMAKE_BUILD_TYPE=${GYRE_BUILD_TYPE:-Release} > build-configure.log \
  || { cat build-configure.log; exit 1; }
cmake --build build -j "$jobs"
