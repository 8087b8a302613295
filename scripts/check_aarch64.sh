#!/bin/bash
# Cross-compiles the neighbour and kernel tests for aarch64 (NEON) with Debian's
# g++-aarch64-linux-gnu and runs them under qemu-user: the SIMD neighbour filter, written once
# with Highway, must compile and find the same neighbours there as on x86-64. Header-only use
# (static SIMD, the target the cross compiler's flags select), without OpenMP.
#   scripts/check_aarch64.sh [WORK_DIR]      (ctest label `cross`, outside the default suite)
# Exit 77 (skipped) when the cross compiler or qemu is missing.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
work=${1:-"$here/build/aarch64"}
cxx=$(command -v aarch64-linux-gnu-g++ || true)
qemu=$(command -v qemu-aarch64 || command -v qemu-aarch64-static || true)
if [ -z "$cxx" ] || [ -z "$qemu" ] || [ ! -d /usr/aarch64-linux-gnu ]; then
  echo "check_aarch64: needs g++-aarch64-linux-gnu and qemu-user (apt); skipped" >&2
  exit 77
fi
mkdir -p "$work/include"
# Only the header-only libraries, not the host's /usr/include (its glibc headers are x86-64's).
ln -sfn /usr/include/hwy "$work/include/hwy"
ln -sfn /usr/include/catch2 "$work/include/catch2"
flags=(-std=c++20 -O1 -fno-math-errno -Wall -Wextra -Wpedantic -Wno-unknown-pragmas -Wno-psabi -I "$here/include" -isystem /usr/include/eigen3
       -isystem "$work/include")
cat >"$work/simd_target.cpp" <<'CPP'
#include <cstdio>
#include "sph/tree/candidate_filter.hpp"
int main() { std::printf("%s, %zu doubles per vector\n", sph::detail::simd_target(), sph::detail::simd_lanes_double()); }
CPP
"$cxx" "${flags[@]}" "$work/simd_target.cpp" -o "$work/simd_target"
"$cxx" "${flags[@]}" "$here/tests/catch_main.cpp" "$here/tests/test_octree.cpp" "$here/tests/test_traversal.cpp" \
  "$here/tests/test_kernels.cpp" -o "$work/sph_tests_aarch64"
echo "aarch64 filter: $("$qemu" -L /usr/aarch64-linux-gnu "$work/simd_target")"
"$qemu" -L /usr/aarch64-linux-gnu "$work/sph_tests_aarch64"
