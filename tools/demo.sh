#!/usr/bin/env bash
# The main job from a fresh Debian 12 machine: installs what is missing, builds,
# and renders the demo scenes with Mosaic and lavapipe, printing time and error.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
tools/build.sh
icd=$PWD/build/mosaic_icd.x86_64.json
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-$(mktemp -d)}
VK_ICD_FILENAMES=$icd vulkaninfo --summary | sed -n '/Devices:/,$p'
echo
echo "== mosaic-bench --quick: the bench scenes on Mosaic and lavapipe (time per frame, image error, scaling) =="
build/tools/mosaic-bench --quick "$@"
echo
echo "== compute kernels on Mosaic and lavapipe =="
build/tools/mosaic-compute-bench --quick
