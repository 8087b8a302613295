#!/usr/bin/env bash
# One entry point for a fresh machine (Debian 12, as root or with sudo):
#   scripts/bootstrap.sh run    install what is missing, build (release), run the default scene
#   scripts/bootstrap.sh test   install what is missing, build (ci: -Werror), run the suite (ctest);
#                               then, given no arguments, build the fuzz harnesses (preset fuzz:
#                               clang) and fuzz each for SPH_FUZZ_SECONDS (default 60; docs/fuzzing.md)
#   scripts/bootstrap.sh peers  install what is missing, build bench_gravity (release) and the peer
#                               benchmarks' Python environment (build/peer-venv: pytreegrav from PyPI,
#                               bench/make_peer_venv.sh); nothing is timed
#   scripts/bootstrap.sh tsan   install clang 16 and LLVM's OpenMP, build the tsan preset (one job:
#                               tens of CPU-minutes), run its suite (ctest --preset tsan [args])
# Idempotent: when every package is present and the build is current it installs and rebuilds
# nothing, and prints only what the scene or the suite prints.
set -euo pipefail
cd "$(dirname "$0")/.."

mode=${1:-run}
shift || true

# Debian packages the build, the tests and the examples need.
packages=(cmake ninja-build g++ libeigen3-dev libhdf5-dev catch2 libcli11-dev libnanoflann-dev libyaml-cpp-dev libhwy-dev
          python3 python3-venv python3-h5py python3-numpy python3-matplotlib clang-format
          clang-14 libclang-rt-14-dev)  # the fuzz preset: clang and libFuzzer
# The tsan preset: clang 16 (clang 14 instantiates the constrained members of an explicitly
# instantiated class template, which the engine library does) and LLVM's OpenMP with Archer.
tsan_packages=(clang-16 libclang-rt-16-dev libomp-16-dev)
[ "$mode" = tsan ] && packages+=("${tsan_packages[@]}")

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "bootstrap: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

build() {  # build PRESET [TARGET...]
  local preset=$1
  shift
  if [ ! -f "build/$preset/CMakeCache.txt" ]; then
    cmake --preset "$preset" >/dev/null
  fi
  local targets=()
  (($#)) && targets=(--target "$@")
  if ! cmake --build --preset "$preset" "${targets[@]}" >"build/$preset/build.log" 2>&1; then
    cat "build/$preset/build.log" >&2
    echo "bootstrap: build failed (log: build/$preset/build.log)" >&2
    exit 1
  fi
}

case "$mode" in
  run)
    build release sod_shock_tube  # only what the default scene runs
    out=output/sod_shock_tube
    ./build/release/bin/sod_shock_tube --out "$out" "$@"
    # The profile picture of the final snapshot against the exact solution (Debian's python3).
    last=$(ls "$out"/snapshot_*.hdf5 | tail -n 1)
    png=$(/usr/bin/python3 examples/plot_profiles.py "$last" --title "Sod shock tube (SPH)" --window=-0.4,0.4 --out "$out/sod_profiles.png")
    echo "profile picture: $png"
    ;;
  test)
    build ci
    if (($#)); then
      exec ctest --preset ci "$@"
    fi
    status=0
    ctest --preset ci || status=$?
    # The fuzz harnesses, each for a bounded time (the fuzzing itself is ctest --preset fuzz).
    if [ ! -f build/fuzz/CMakeCache.txt ] || [ -n "${SPH_FUZZ_SECONDS:-}" ]; then
      cmake --preset fuzz -DSPH_FUZZ_SECONDS="${SPH_FUZZ_SECONDS:-60}" >/dev/null
    fi
    build fuzz
    ctest --preset fuzz || status=$?
    exit "$status"
    ;;
  peers)
    build release bench_gravity
    bench/make_peer_venv.sh build/peer-venv >/dev/null
    echo "peers: build/release/bench/bench_gravity and build/peer-venv/bin/python bench/peer_pytreegrav.py (bench/README.md)"
    ;;
  tsan)
    if [ ! -f build/tsan/CMakeCache.txt ]; then
      cmake --preset tsan >/dev/null
    fi
    cmake --build --preset tsan -j1 >build/tsan/build.log 2>&1 || { tail -n 40 build/tsan/build.log >&2; exit 1; }
    exec ctest --preset tsan "$@"
    ;;
  *)
    echo "usage: scripts/bootstrap.sh run|test|peers|tsan [args...]" >&2
    exit 2
    ;;
esac
