#!/usr/bin/env bash
# Installs the Debian 12 packages Mosaic needs, only those missing. Run as root or
# with sudo available. Safe to run again.
set -euo pipefail
packages=(
  build-essential cmake ninja-build ccache python3 pkg-config clang
  libvulkan-dev vulkan-tools vulkan-validationlayers mesa-vulkan-drivers
  spirv-headers spirv-tools glslang-tools glslang-dev
  llvm-19-dev libglm-dev libgtest-dev libgmock-dev libbenchmark-dev libpng-dev xvfb
  vkd3d-demos  # vkd3d-gears: a third real program for the presenting tests
  libx11-dev libxcb1-dev libxcb-shm0-dev libx11-xcb-dev  # WSI headers (the ICD dlopens the libraries)
  libwayland-dev wayland-protocols weston  # Wayland headers, xdg-shell for the test, headless compositor
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
echo "setup: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
