#!/usr/bin/env bash
# The triaxial benchmark (issue: the triaxial test): a 3,000-grain specimen (the 2016 study's
# size) to 15 % axial strain in the rigid and the realistic (membrane) form, 2 threads; prints
# BENCH triaxial grains=N form=rigid|membrane axial_strain=X wall_s=X peak_rss_mb=X
# Usage: [FORMS="rigid membrane"] bench/triaxial_bench.sh [DIR]
# (long: 35-60 minutes per form on 2 cores; keep the machine otherwise idle)
set -euo pipefail
app="$(cd "$(dirname "$0")/.." && pwd)/build/apps/avatar"
dir="${1:-$(dirname "$0")/../build/triaxial-bench}"
mkdir -p "$dir"
for form in ${FORMS:-rigid membrane}; do
  cfg="$dir/$form.cfg"
  printf 'form = %s\ngrains = 3000\ngrains_across = 12\naxial_strain = 0.15\noutput_every_strain = 0.05\n' "$form" > "$cfg"
  /usr/bin/time -v "$app" triaxial "$cfg" -o "$dir/$form" > "$dir/$form.out" 2> "$dir/$form.log"
  line=$(grep '^TRIAXIAL' "$dir/$form.out")
  wall=$(sed -n 's/.*wall_s=\([0-9.]*\).*/\1/p' <<< "$line")
  rss=$(awk '/Maximum resident set size/ {printf "%.0f", $6 / 1024}' "$dir/$form.log")
  strain=$(tail -1 "$dir/$form/curves.csv" | cut -d, -f1)
  echo "BENCH triaxial grains=3000 form=$form axial_strain=$strain wall_s=$wall peak_rss_mb=$rss"
done
