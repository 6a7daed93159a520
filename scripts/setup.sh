#!/usr/bin/env bash
# Installs what vservo-sim needs from Debian's packages (idempotent: only what is missing),
# then configures build/ (Release) and builds.
#
#   scripts/setup.sh            the packages a run needs; builds the program (vservo-sim) only
#   scripts/setup.sh --all      also the packages of the tests, benchmarks, videos, plots and
#                               fuzzing; builds everything (tests, benchmark)
#   scripts/setup.sh --no-build [--all]     install only
#   scripts/setup.sh --list run|all         print a package list (the README shows them)
set -euo pipefail
cd "$(dirname "$0")/.."

# Keep these two lists and the README's in step: test/test_docs.cpp compares them.
run_packages=(build-essential cmake libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
              libopencv-core-dev libopencv-imgproc-dev liborocos-kdl-dev
              liburdfdom-dev)
all_packages=(catch2 libbenchmark-dev python3-matplotlib parallel ffmpeg clang libclang-rt-14-dev
              pybind11-dev python3-dev python3-pandas python3-pytest python3-nbconvert
              python3-nbclient python3-ipykernel help2man libhdf5-dev python3-h5py python3-tables
              libvisp-vs-dev libvisp-robot-dev)

all=0 build=1
while (($#)); do
  case $1 in
    --all) all=1 ;;
    --no-build) build=0 ;;
    --list)
      case ${2:-} in
        run) echo "${run_packages[*]}" ;;
        all) echo "${all_packages[*]}" ;;
        *) echo "setup.sh: --list takes run or all" >&2; exit 2 ;;
      esac
      exit 0 ;;
    -h|--help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "setup.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

packages=("${run_packages[@]}")
((all)) && packages+=("${all_packages[@]}")
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=(); [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

((build)) || exit 0
# The tests need --all's packages: a first plain set-up leaves them out; --all puts them in,
# and they stay in for later plain set-ups.
testing=()
if ((all)); then testing=(-DBUILD_TESTING=ON)
elif [ ! -f build/CMakeCache.txt ]; then testing=(-DBUILD_TESTING=OFF)
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${testing[@]}" >/dev/null
if ((all)); then
  cmake --build build -j"$(nproc)" >&2
else
  cmake --build build -j"$(nproc)" --target vservo-sim >&2
fi
