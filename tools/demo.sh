#!/usr/bin/env bash
# The main job from a fresh Debian 12 machine: installs what is missing, builds,
# and renders the demo scenes with Mosaic and lavapipe, printing time and error.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
tools/build.sh
icd=$PWD/build/mosaic_icd.x86_64.json
if [ -x build/tools/mosaic-bench ]; then
  exec build/tools/mosaic-bench "$@"
fi
echo "demo: Mosaic has no rasterizer yet, so there are no scenes to render."
echo "demo: running vulkaninfo on Mosaic instead (VK_ICD_FILENAMES=$icd):"
echo
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-$(mktemp -d)}
VK_ICD_FILENAMES=$icd vulkaninfo --summary
