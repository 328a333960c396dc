#!/usr/bin/env bash
# The whole test suite: install, build a sanitized tree (address + undefined), a release tree
# with warnings as errors and a clang tree of the parsers' fuzz targets (libFuzzer, ASan + UBSan);
# run every test in the first two and each fuzz target for a bounded time (docs/fuzzing.md).
# The last line is ctest's summary.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
echo "== installed ($SECONDS s)"
# Line tables only (-g1): a sanitizer's report still names file:line, and the tree compiles in
# about two thirds of the time of -g's (robot_system.cpp: 17 s against 26 s).
bash scripts/build.sh build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBIPEDSIM_SANITIZE=ON \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
  -DBIPEDSIM_WERROR=ON -DBIPEDSIM_BUILD_BENCH=OFF -DBIPEDSIM_PYTHON=OFF
bash scripts/build.sh build -DCMAKE_BUILD_TYPE=Release -DBIPEDSIM_WERROR=ON
CC=clang CXX=clang++ BUILD_TARGET=fuzz_targets bash scripts/build.sh build-fuzz \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBIPEDSIM_FUZZ=ON -DBIPEDSIM_WERROR=ON \
  -DBIPEDSIM_BUILD_TESTS=OFF -DBIPEDSIM_BUILD_BENCH=OFF -DBIPEDSIM_MPI=OFF \
  -DBIPEDSIM_PYTHON=OFF -DBIPEDSIM_TEST_INSTALL=OFF \
  -DBIPEDSIM_FUZZ_SECONDS="${BIPEDSIM_FUZZ_SECONDS:-45}"
echo "== built ($SECONDS s)"
echo "== tests under AddressSanitizer + UndefinedBehaviorSanitizer"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)" --timeout 600
echo "== fuzzing the parsers (libFuzzer), ${BIPEDSIM_FUZZ_SECONDS:-45} s a target ($SECONDS s)"
ctest --test-dir build-fuzz -V -j"$(nproc)" --timeout 600
echo "== tests, release build ($SECONDS s)"
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600
