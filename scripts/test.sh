#!/usr/bin/env bash
# The whole test suite: install, build a sanitized tree (address + undefined) and a release tree
# with warnings as errors, run every test in both. The last line is ctest's summary.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBIPEDSIM_SANITIZE=ON \
  -DBIPEDSIM_WERROR=ON -DBIPEDSIM_BUILD_BENCH=OFF -DBIPEDSIM_PYTHON=OFF
bash scripts/build.sh build -DCMAKE_BUILD_TYPE=Release -DBIPEDSIM_WERROR=ON
echo "== tests under AddressSanitizer + UndefinedBehaviorSanitizer"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)" --timeout 600
echo "== tests, release build"
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600
