#!/usr/bin/env bash
# Fuzzes the scenario loader with libFuzzer: builds build-fuzz/ with clang++ (ASan, UBSan,
# coverage on every library), then runs fuzz-scenario and fuzz-set for SECONDS/2 each on a
# scratch copy of test/fuzz/corpus/ (the committed corpus does not grow).
# Usage: scripts/fuzz.sh [SECONDS]   (default 60). Exits non-zero on any crash, leak,
# timeout or out-of-memory; the input is left in build-fuzz/artifacts/HARNESS/ (minimise it
# with `build-fuzz/test/fuzz/fuzz-HARNESS -minimize_crash=1 -runs=10000 FILE`, then save it
# in test/fuzz/regressions/HARNESS/). scripts/fuzz.sh -h | --help: this text.
set -euo pipefail
case ${1:-} in -h | --help) sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; exit 0 ;; esac
cd "$(dirname "$0")/.."

seconds=${1:-60}
[[ $seconds =~ ^[0-9]+$ ]] && ((seconds >= 2)) || { echo "usage: $0 [SECONDS >= 2]" >&2; exit 2; }
command -v clang++ >/dev/null ||
  { echo "fuzz: clang++ not found (apt-get install clang libclang-rt-14-dev)" >&2; exit 2; }

# -fsanitize=fuzzer-no-link: coverage for libFuzzer in every library; the harnesses add
# -fsanitize=fuzzer (test/fuzz/CMakeLists.txt). Debug keeps the asserts on.
flags="-fsanitize=address,undefined,float-cast-overflow,fuzzer-no-link -fno-sanitize-recover=all"
flags+=" -fno-omit-frame-pointer -O1 -g"
flags+=" -DEIGEN_MALLOC_ALREADY_ALIGNED=1"  # as KDL's build: scripts/sanitize.sh says why
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug \
      -DCMAKE_CXX_FLAGS="$flags" -DVSERVO_FUZZ=ON -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON \
      >/dev/null
start=$SECONDS
cmake --build build-fuzz -j"$(nproc)" --target fuzz-scenario fuzz-set >&2
echo "fuzz: build $((SECONDS - start)) s"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
failed=()
for h in scenario set; do
  rm -rf "build-fuzz/artifacts/$h"  # only this run's findings
  mkdir -p "$scratch/$h" "build-fuzz/artifacts/$h"
  cp -R test/fuzz/corpus/$h/. "$scratch/$h/"
  log=build-fuzz/fuzz-$h.log
  rc=0
  build-fuzz/test/fuzz/fuzz-$h -max_total_time=$((seconds / 2)) -rss_limit_mb=1024 -timeout=10 \
    -max_len=4096 -dict=test/fuzz/schema.dict -print_final_stats=1 \
    -artifact_prefix="build-fuzz/artifacts/$h/" "$scratch/$h" >"$log" 2>&1 || rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  last=$(grep -E '^#[0-9]+.*cov: ' "$log" | tail -1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  echo "fuzz-$h: ${execs:-?} executions, cov: ${cov:-?} ft: ${ft:-?}, exit $rc (log $log)"
  if ((rc != 0)); then
    failed+=("$h")
    grep -E '^(==[0-9]+==ERROR|SUMMARY|fuzz: |.*runtime error)|Test unit written to' "$log" >&2 || true
  fi
done
((${#failed[@]} == 0)) || { echo "fuzz: FAILED: ${failed[*]}" >&2; exit 1; }
echo "fuzz: no crash, leak, timeout or OOM"
