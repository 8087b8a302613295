#!/bin/sh
# Initial conditions and run, as SWIFT's examples do (from the repository root; the release build):
#   sh examples/kelvin_helmholtz/run.sh [OUTPUT_DIR]
set -e
out=${1:-output/sph_kelvin_helmholtz}
bin=${SPH_BIN:-build/release/bin}
mkdir -p "$out"
"$bin/sph" ic kelvin-helmholtz --n 128 --out "$out/kelvin-helmholtz.hdf5"
cd "$out" && "$OLDPWD/$bin/sph" run "$OLDPWD/examples/kelvin_helmholtz/params.yml"
