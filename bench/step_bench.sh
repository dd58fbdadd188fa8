#!/usr/bin/env bash
# The LS-DEM step benchmark (issue: LS-DEM core): dense periodic packings of the Yade reference
# superellipsoid and of 8 irregular grains, 2,000 and 20,000 grains at 10 and 20 cells across,
# 1 and 2 threads, one BENCH line per run. Packings are generated once into DIR (default
# build/step-bench, ~3 min each).
# Usage: bench/step_bench.sh [DIR] [STEPS]
set -euo pipefail
app="$(dirname "$0")/../build/apps/avatar"
dir="${1:-$(dirname "$0")/../build/step-bench}"
steps="${2:-20}"
mkdir -p "$dir"
for shape in superellipsoid irregular; do
 prefix=$([[ $shape == irregular ]] && echo irr || echo n)
 for grains in 2000 20000; do
  for cells in 10 20; do
    out="$dir/${prefix}${grains}_c${cells}"
    [[ -s "$out/state.txt" ]] || "$app" step-bench --generate "$grains" --cells "$cells" --shape "$shape" -o "$out" > "$out.log" 2>&1
    voxel=$(grep -o -- '--voxel-size [0-9.e-]*' "$out.log" | cut -d' ' -f2)
    for threads in 1 2; do
      "$app" step-bench --avatars "$out/avatars" --state "$out/state.txt" --voxel-size "$voxel" --steps "$steps" --threads "$threads"
    done
    if [[ $grains -eq 2000 && $shape == superellipsoid ]]; then
      "$app" step-bench --avatars "$out/avatars" --state "$out/state.txt" --voxel-size "$voxel" --steps "$steps" --threads 1 --distinct-avatars
      "$app" step-bench --avatars "$out/avatars" --state "$out/state.txt" --voxel-size "$voxel" --steps "$steps" --threads 1 --per-node
    fi
  done
done
done
