#!/usr/bin/env bash
# Set up, build with warnings as errors, and run the test suite twice (on
# every core: the tests share no files and none is timed):
# the release build, then an AddressSanitizer + UBSan build; then the MPI
# sweep's checks in an MPI build and the fuzzers' CI pass.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DWR_WERROR=ON -DWR_SANITIZE=ON >/dev/null
cmake --build build-asan -j2
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -LE slow -j "$(nproc)"
# the sweep on MPI ranks (issue 15): a -DWR_MPI=ON build of the CLI and the
# sweep test, and its MPI checks (mpirun -np 3 on the loopback)
bash scripts/setup.sh mpi
cmake -S . -B build-mpi -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWR_WERROR=ON -DWR_MPI=ON >/dev/null
cmake --build build-mpi -j2 --target winkrock_cli test_sweep
ctest --test-dir build-mpi --output-on-failure -R '^sweep_mpi$'
# the input readers under libFuzzer (clang, ASan + UBSan) from the seed
# corpus, seed 1 and a fixed number of runs each (capped at 150 s): a finding
# fails the run and names the input (docs/fuzzing.md)
bash scripts/fuzz.sh --ci
