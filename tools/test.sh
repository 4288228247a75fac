#!/usr/bin/env bash
# The whole test suite from a fresh Debian 12 machine: installs what is missing,
# builds (normal and ASan+UBSan), and runs every test. This is what .ci/run runs.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
jobs=$(nproc)
echo "== build (RelWithDebInfo) =="
MOSAIC_BUILD_DIR=build tools/build.sh -DMOSAIC_WERROR=ON
echo "== tests =="
ctest --test-dir build --output-on-failure -j"$jobs" --timeout 600
echo "== tests with the interpreter backend =="
MOSAIC_BACKEND=interp ctest --test-dir build --output-on-failure -j"$jobs" --timeout 600
echo "== build (ASan + UBSan) =="
MOSAIC_BUILD_DIR=build-asan tools/build.sh -DMOSAIC_SANITIZE=ON -DMOSAIC_WERROR=ON
echo "== tests under sanitizers =="
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs" --timeout 900 -LE no-sanitize
