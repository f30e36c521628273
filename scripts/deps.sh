#!/usr/bin/env bash
# Installs the Debian 12 packages liex needs to build, test and benchmark (skips what is present).
set -euo pipefail
packages=(cmake make ninja-build g++ pkg-config libeigen3-dev libpng-dev nlohmann-json3-dev libcli11-dev
          libgtest-dev libgmock-dev googletest libbenchmark-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "liex: installing Debian packages: ${missing[*]}" >&2
  SUDO=""; [[ $(id -u) == 0 ]] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq || echo "liex: apt-get update failed; trying the existing package lists" >&2
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# Optional: LibTorch for the CNN baseline (examples/baselines, -DLIEX_WITH_CNN=ON). Best effort: when it
# cannot be installed the project builds and tests without the CNN.
if [[ "${LIEX_NO_CNN:-0}" != 1 ]] && ! dpkg-query -W -f='${Status}' libtorch-dev 2>/dev/null | grep -q "install ok installed"; then
  echo "liex: installing libtorch-dev (optional, for the CNN baseline; LIEX_NO_CNN=1 skips it)" >&2
  SUDO=""; [[ $(id -u) == 0 ]] || SUDO="sudo"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends libtorch-dev >/dev/null ||
    echo "liex: libtorch-dev could not be installed; building without the CNN baseline" >&2
fi
