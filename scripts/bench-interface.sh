#!/usr/bin/env bash
# Print the cost of one sliding-interface rebuild against one transport step
# (2D drum, 5120 cells; 3D drum, ~97 000 cells), serial and on 2 ranks.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh > /dev/null
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
./build/bench_interface
echo
mpirun -np 2 ./build/bench_interface
