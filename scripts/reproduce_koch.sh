#!/usr/bin/env bash
# Reproduce the experiments of S. Koch 2010 (extended visual servoing for grasping) and write the page.
#
#   scripts/reproduce_koch.sh [BUILD_DIR]      (default BUILD_DIR: build)
#   scripts/reproduce_koch.sh -h | --help       this text
#
# Runs /usr/bin/python3 scripts/koch_report.py with the repository's paths: the trials of
# scenarios/koch/trials.yaml (default and noise-free), the studies of scenarios/koch/studies/,
# the grasp, recovery and failure runs into runs/koch/ (scratch: each sweep's folder is
# replaced), the figures into docs/figures/koch/, the page docs/koch2010.md, written in full.
# JOBS (default 2) parallel runs of a sweep. About 720 runs: under 3 minutes of CPU, 1.5 minutes
# on 2 cores (/usr/bin/time -v scripts/reproduce_koch.sh); the same bytes on a rerun.
#
# Fails with a one-line message and a non-zero exit if the binary is missing, a run fails or
# the page cannot be written. The report prints one line per step on stderr.
set -euo pipefail

prog=reproduce_koch.sh
die() { echo "$prog: error: $*" >&2; exit 1; }
case ${1:-} in
  -h | --help) sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; exit 0 ;;
  -*) die "unknown option '$1' (usage: scripts/reproduce_koch.sh [BUILD_DIR]; see --help)" ;;
esac
[[ $# -le 1 ]] || die "usage: scripts/reproduce_koch.sh [BUILD_DIR]"

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
build="${1:-build}"
sim="$build/vservo-sim"
python=/usr/bin/python3

[[ -x $sim && ! -d $sim ]] ||
  die "$sim: no such executable (configure and build first: cmake --build $build)"
[[ -x $python ]] || die "$python not found (the report needs Debian's python3-matplotlib)"

exec "$python" scripts/koch_report.py --sim "$sim" --runs runs/koch --doc docs/koch2010.md \
  --figures docs/figures/koch --jobs "${JOBS:-2}"
