#!/usr/bin/env bash
# Installs the built tree into a scratch prefix, then configures, builds and runs the downstream
# project against it. Usage: run.sh BUILD_DIR SOURCE_DIR
set -eu
build="$1"; src="$2"
prefix="$build/downstream-install"
rm -rf "$prefix" "$build/downstream-build"
cmake --install "$build" --prefix "$prefix" > /dev/null
cmake -S "$src/tests/downstream" -B "$build/downstream-build" -DCMAKE_PREFIX_PATH="$prefix" > /dev/null
cmake --build "$build/downstream-build" -j2 > /dev/null
"$build/downstream-build/downstream"
