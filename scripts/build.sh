#!/usr/bin/env bash
# Installs missing packages, then configures and builds avatar in ./build (kept between runs).
# Warnings are errors, as in CI.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DAVATAR_WERROR=ON > build-configure.log 2>&1 || { cat build-configure.log; exit 1; }
cmake --build build -j2
