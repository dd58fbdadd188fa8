#!/usr/bin/env bash
# The whole test suite: build (scripts/build.sh), then every test with ctest on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build -j2 --output-on-failure
