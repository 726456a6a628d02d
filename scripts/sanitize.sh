#!/usr/bin/env bash
# Build with AddressSanitizer and UBSan into ./build-sanitize and run the
# serial tests (those not under mpirun: the MPI runtime's own allocations
# are not Gyre's to fix). Prints how long the build and the tests took.
#   GYRE_JOBS=N bash scripts/sanitize.sh [ctest -R pattern]
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${GYRE_JOBS:-$(nproc)}
start=$(date +%s)
# Release: any other build type links deal.II's debug library, whose
# assertions are another check than the sanitizers' (and ten times slower).
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Release -DGYRE_SANITIZE=ON \
  > build-sanitize-configure.log || { cat build-sanitize-configure.log; exit 1; }
cmake --build build-sanitize -j "$jobs"
built=$(date +%s)
# Leaks are those of MPI and Trilinos singletons at exit; errors of any
# kind stop the test that meets them.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:halt_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cd build-sanitize
status=0
ctest --output-on-failure -j "$jobs" -E '^mpi2\.' ${1:+-R "$1"} || status=$?
done_at=$(date +%s)
echo "sanitizer build: $((built - start)) s, serial tests: $((done_at - built)) s"
exit $status
