#!/usr/bin/env bash
# Configures and builds Mosaic into build/ (or $MOSAIC_BUILD_DIR). Extra arguments go to cmake.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${MOSAIC_BUILD_DIR:-build}
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=${MOSAIC_BUILD_TYPE:-RelWithDebInfo} "$@" >/dev/null
cmake --build "$dir"
