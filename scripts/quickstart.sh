#!/usr/bin/env bash
# Install the dependencies, build, and run the default case.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/gyre prm/rotating-scalar.prm
echo "Results in output-rotating-scalar/: open solution.pvd in ParaView; monitor.csv is the time series."
