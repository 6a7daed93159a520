#!/usr/bin/env bash
# Builds everything with GCC's AddressSanitizer and UndefinedBehaviorSanitizer in build-asan/
# (tests included, the benchmark left out) and runs the whole ctest suite under them: any
# memory error, leak or undefined behaviour fails its test.
# Usage: scripts/sanitize.sh [CTEST ARGS...]   e.g. -E fuzz_regressions, -R cli
#        scripts/sanitize.sh -h | --help       this text
set -euo pipefail
case ${1:-} in -h | --help) sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; exit 0 ;; esac
cd "$(dirname "$0")/.."

flags="-fsanitize=address,undefined -fsanitize=float-cast-overflow -fno-sanitize-recover=all"
flags+=" -fno-omit-frame-pointer -O1 -g"
# Eigen stops trusting malloc's 16-byte alignment under ASan and offsets its buffers by hand,
# while KDL, built without ASan, frees them with plain free(): both sides must agree. ASan's
# malloc, which KDL's calls reach in this process too, returns 16-byte-aligned blocks.
flags+=" -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
cmake -S . -B build-asan -DCMAKE_CXX_COMPILER=g++ -DCMAKE_BUILD_TYPE=Debug \
      -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON \
      -DCMAKE_DISABLE_FIND_PACKAGE_pybind11=ON >/dev/null  # a sanitized module needs a sanitized Python
start=$SECONDS
cmake --build build-asan -j"$(nproc)" >&2
built=$SECONDS

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export VSERVO_SANITIZED=1  # tests that limit the address space step aside (ASan reserves terabytes)
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
rc=0
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" "$@" || rc=$?
echo "sanitize: build $((built - start)) s, tests $((SECONDS - built)) s"
exit "$rc"
