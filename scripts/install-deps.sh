#!/usr/bin/env bash
# Installs the Debian 12 packages avatar needs, only those that are missing (needs root).
set -euo pipefail
packages=(g++ make cmake pkg-config
  libopenvdb-dev libopenvdb-tools libblosc-dev libboost-iostreams-dev libimath-dev
  libtbb-dev libeigen3-dev libcgal-dev libtiff-dev catch2)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
