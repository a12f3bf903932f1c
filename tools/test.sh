#!/usr/bin/env bash
# Sets up, builds and runs every test: the Release build (all suites), then an
# AddressSanitizer + UndefinedBehaviorSanitizer build of the unit suites (label "unit"; the
# end-to-end runs of the binary, label "e2e", fly whole commands and run in Release), then a short run
# of each fuzz target (clang, libFuzzer; TRICERT_FUZZ_SECONDS each, default 20).
# The benchmarks are not built here (no test runs them; tools/run-defaults.sh and the
# README's bench commands build them), which keeps the whole run under 45 minutes on 2 cores.
# Build trees: build/, build-asan/, build-fuzz/. Exits non-zero on the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup-debian.sh
jobs=$(nproc)

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DTRICERT_BUILD_BENCH=OFF
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"

cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DTRICERT_SANITIZE=ON -DTRICERT_BUILD_BENCH=OFF
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs" -L unit

cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DTRICERT_FUZZ=ON \
  -DTRICERT_BUILD_TESTS=OFF -DTRICERT_BUILD_BENCH=OFF -DTRICERT_FUZZ_SECONDS="${TRICERT_FUZZ_SECONDS:-20}"
cmake --build build-fuzz -j"$jobs" --target tricert_fuzz_scenario tricert_fuzz_cli
ctest --test-dir build-fuzz --output-on-failure
