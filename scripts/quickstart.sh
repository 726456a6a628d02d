#!/usr/bin/env bash
# Install the dependencies, build, and run the default case.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
# The reference paper's rotating drum, rotor/stator, its first 20 s (the
# whole case runs to 100 s: see doc/validation/drum.md).
./build/gyre --set 'Time/End time=20' prm/drum/rotor-stator.prm
echo "Results in output-drum-rotor-stator/: open solution.pvd in ParaView; monitor.csv is the time series, profile-t*.csv the radial profiles."
