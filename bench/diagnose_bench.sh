#!/usr/bin/env bash
# The diagnosis benchmark (issue: model discrepancy): `avatar diagnose` on the Karlsruhe fine sand
# drained tests, calibrated on a spread half, the four candidates, LS-DEM periodic element tests;
# prints the verb's line
#   BENCH diagnose tests=N candidates=N simulations=N wall_s=X cause=ID gain=X
# Usage: bench/diagnose_bench.sh KFSDB_DIR [OUT] [extra avatar diagnose flags...]
# (KFSDB_DIR: ../shared/data/measured/kfsdb-drained; the data are read in place, never copied.)
# Long: hours at the default budgets on 2 cores; --grains, --evaluations-per-parameter and
# --max-axial-strain trade accuracy for time.
set -euo pipefail
data="${1:?give the KFSDB folder}"
app="$(cd "$(dirname "$0")/.." && pwd)/build/apps/avatar"
out="${2:-$(dirname "$0")/../build/diagnose-bench}"
shift $(( $# > 1 ? 2 : 1 ))
"$app" diagnose --measured "$data"/TMD*.dat -o "$out" "$@" 2> "$out.log" | grep '^BENCH diagnose'
