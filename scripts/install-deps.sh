#!/usr/bin/env bash
# Installs every Debian 12 package locshade builds, tests and runs with.
# Idempotent: packages already present are skipped, so a second run is fast
# and needs no network.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git clang-format
  libvulkan-dev vulkan-validationlayers mesa-vulkan-drivers glslang-tools
  libglm-dev libtinygltf-dev nlohmann-json3-dev libstb-dev libeigen3-dev
  libcli11-dev libopenimageio-dev openimageio-tools libgtest-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: need root to install: ${missing[*]}" >&2
  exit 1
fi

export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
