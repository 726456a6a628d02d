#!/usr/bin/env bash
# Install the Debian packages Gyre needs. Idempotent: returns at once when
# everything is already present. Must run as root (or via sudo) on Debian 12.
set -euo pipefail

packages=(
  build-essential cmake
  libdeal.ii-dev          # deal.II 9.4 with p4est, Trilinos, Open MPI
  libopenblas0-serial     # optimised BLAS for Trilinos' GMRES (the reference BLAS
                          # made its orthogonalisation 42 % of a rotor/stator run);
                          # serial, so that MPI ranks do not start threads
  libgtest-dev            # unit tests
  openmpi-bin             # mpirun for the MPI tests
  numdiff                 # tolerant comparison of test outputs
  python3 python3-matplotlib python3-numpy  # plotting and post-processing scripts
  python3-scipy           # scripts/compare-drum-gravity.py (a KD-tree; minutes without it)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
