#!/usr/bin/env bash
# The simulator's four-point IBVS against ViSP's (vservo-visp-reference): the same poses, error
# norms and velocities at every common iteration (test/visp_compare.py, tolerance 1e-9).
# Usage: visp_test.sh VSERVO_SIM VISP_REFERENCE SOURCE_DIR PYTHON3
# Exit 77 (skipped) while scenarios/vs/ibvs_4points.yaml does not exist.
set -u
if [ $# -ne 4 ] || [ "${1:-}" = -h ] || [ "${1:-}" = --help ]; then
  sed -n '2,5p' "$0" | sed 's/^# \{0,1\}//'
  [ $# -eq 1 ] && exit 0 || exit 2
fi
sim=$1 ref=$2 src=$3 py=$4
scenario=$src/scenarios/vs/ibvs_4points.yaml
[ -f "$scenario" ] || { echo "SKIP: $scenario does not exist yet"; exit 77; }
work=$(mktemp -d) || exit 1
trap 'rm -rf "$work"' EXIT

"$sim" run "$scenario" --out "$work/ours.csv" || { echo "FAIL: vservo-sim run exited $?"; exit 1; }
"$ref" --scheme ibvs --gain 0.5 --iterations 200 --threshold 1e-3 >"$work/visp.csv" ||
  { echo "FAIL: vservo-visp-reference exited $?"; exit 1; }
"$py" "$src/test/visp_compare.py" "$work/ours.csv" "$work/visp.csv"
