#!/usr/bin/env bash
# Installs every Debian 12 package locshade builds, tests and runs with.
# Idempotent: packages already present are skipped, so a second run is fast
# and needs no network.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git clang-format
  libvulkan-dev vulkan-validationlayers mesa-vulkan-drivers glslang-tools
  libglm-dev libtinygltf-dev nlohmann-json3-dev libstb-dev libeigen3-dev
  libcli11-dev libopenimageio-dev openimageio-tools libpng-dev libgtest-dev libopenblas-dev
  libboost-dev chromium python3-venv
  # xmllint checks compare's JUnit reports against the schema CI tools read.
  libxml2-utils
  # The render-farm stage (scripts/slurm-test.sh): a one-node Slurm cluster,
  # 3.5 MB of packages; their services are not started (the stage starts them).
  slurm-wlm munge
)
# Node.js and npm drive the browser test (and gltf-validator): Debian's,
# unless the machine already has them (a Node.js from elsewhere brings its
# own npm, which Debian's npm package would conflict with).
if ! command -v node >/dev/null 2>&1; then
  packages+=(nodejs npm)
elif ! command -v npm >/dev/null 2>&1; then
  packages+=(npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# Khronos glTF-Validator checks the edited-scene export in the tests when
# Node.js is present; a failed install only skips that check.
install_validator() {
  if command -v npm >/dev/null 2>&1 && ! npm ls -g gltf-validator >/dev/null 2>&1; then
    npm install -g --silent gltf-validator@2.0.0-dev.3.10 >/dev/null 2>&1 ||
      echo "install-deps: npm could not install gltf-validator; the export test will skip it" >&2
  fi
}

if [ ${#missing[@]} -eq 0 ]; then
  install_validator
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: need root to install: ${missing[*]}" >&2
  exit 1
fi

export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
install_validator
