#!/usr/bin/env bash
# Install the dependencies, build, and run the whole test suite (serial and
# MPI tests).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cd build
ctest --output-on-failure -j "${GYRE_JOBS:-$(nproc)}"
