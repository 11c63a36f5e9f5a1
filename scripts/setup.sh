#!/usr/bin/env bash
# ompl_ddp set-up: installs the Debian packages that are missing, builds in Release, then
#   setup.sh demo   runs the demo (scripts/demo.sh)
#   setup.sh test   runs the whole test suite with ctest
# Idempotent: installed packages and an up-to-date build are skipped. Run as root on Debian 12.
set -euo pipefail
mode=${1:-demo}
case "$mode" in demo|test|build) ;; *) echo "usage: $0 demo|test|build" >&2; exit 2 ;; esac
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

packages=(build-essential cmake pkg-config git
  libeigen3-dev libfcl-dev libccd-dev liboctomap-dev libassimp-dev libyaml-cpp-dev zlib1g-dev nlohmann-json3-dev libcli11-dev
  libompl-dev ompl-demos libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libtorch-dev libopenblas0-openmp libmujoco-dev libqhull-dev
  libegl-dev libegl-mesa0 libgl1-mesa-dri libgl-dev libpng-dev
  libgtest-dev libgmock-dev libbenchmark-dev python3-matplotlib python3-numpy python3-yaml
  libjs-three chromium
  clang libclang-rt-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "== installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "== all ${#packages[@]} Debian packages present"
fi

# libtorch loads whatever libblas.so.3 points to. Installing libopenblas0-openmp selects it
# (priority 95 over the reference BLAS's 10), unless the alternative was set by hand: select it
# here so that matrix products run on OpenBLAS (10x the reference BLAS's speed here).
blas_alt=libblas.so.3-$(gcc -dumpmachine)
openblas=/usr/lib/$(gcc -dumpmachine)/openblas-openmp/libblas.so.3
current=$(update-alternatives --query "$blas_alt" 2>/dev/null | awk '/^Value:/{print $2}')
if [ "$current" != "$openblas" ]; then
  echo "== selecting OpenBLAS for $blas_alt (was: ${current:-none})"
  update-alternatives --set "$blas_alt" "$openblas"
fi

jobs=$(nproc)
build=build
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DOMPL_DDP_WERROR=ON
fi
echo "== building ($jobs jobs)"
cmake --build "$build" -j "$jobs"

# libtorch's OpenMP threads already use the cores; OpenBLAS must not add its own.
export OPENBLAS_NUM_THREADS=1
# What libtorch computes with; a reference BLAS here means the alternative above did not hold.
build/ddp info --system --no-measure | sed 's/^/   /'
if build/ddp info --system --no-measure 2>&1 | grep -q "BLAS: reference"; then
  echo "error: libtorch loads the reference BLAS; see the warning above" >&2
  exit 1
fi
case "$mode" in
  demo) exec bash scripts/demo.sh ;;
  build) exit 0 ;;
esac

# test: 1. the whole suite in the Release build.
start=$(date +%s)
status=0
echo "== 1/3 test suite (build/)"
(cd "$build" && ctest --output-on-failure -j "$jobs" --timeout 1200 -LE timing) || status=1
# The tests that assert on wall-clock time (label timing), with generous bounds and up to three
# tries, so that a machine busy with other work does not fail them.
(cd "$build" && ctest --output-on-failure -j "$jobs" --timeout 1200 -L timing --repeat until-pass:3) || status=1

# 2. AddressSanitizer + UndefinedBehaviorSanitizer build of everything that does not link
#    libtorch (core stages, the simulator, the fuzz replays), and its tests.
echo "== 2/3 sanitizer build (build-asan/: ASan + UBSan, without libtorch)"
if [ ! -f build-asan/CMakeCache.txt ]; then
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOMPL_DDP_SANITIZE=ON -DOMPL_DDP_WERROR=ON \
    -DOMPL_DDP_WITH_TORCH=OFF -DOMPL_DDP_BUILD_BENCHMARKS=OFF
fi
cmake --build build-asan -j "$jobs"
(cd build-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS=suppressions=$root/scripts/lsan.supp ctest --output-on-failure -j "$jobs" --timeout 600) || status=1

# 3. libFuzzer harnesses (clang), each run for a short fixed time; any crash, leak or
#    sanitizer report fails. Longer runs: docs/HARDENING.md ("Fuzzing").
echo "== 3/3 fuzzing (build-fuzz/: clang, libFuzzer + ASan + UBSan, ${OMPL_DDP_FUZZ_SECONDS:-30} s per harness)"
if [ ! -f build-fuzz/CMakeCache.txt ]; then
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOMPL_DDP_FUZZ=ON \
    -DOMPL_DDP_WITH_TORCH=OFF -DOMPL_DDP_WITH_SIM=OFF -DOMPL_DDP_BUILD_TESTS=OFF -DOMPL_DDP_BUILD_BENCHMARKS=OFF \
    -DOMPL_DDP_FUZZ_SECONDS="${OMPL_DDP_FUZZ_SECONDS:-30}"
fi
cmake --build build-fuzz -j "$jobs"
(cd build-fuzz && ctest -L fuzz --output-on-failure -j "$jobs") || status=1

echo "== tests finished in $(( $(date +%s) - start )) s: $([ $status -eq 0 ] && echo passed || echo FAILED)"
exit $status
