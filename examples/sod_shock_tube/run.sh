#!/bin/sh
# Initial conditions and run, as SWIFT's examples do (from the repository root; the release build):
#   sh examples/sod_shock_tube/run.sh [OUTPUT_DIR]
set -e
out=${1:-output/sph_sod_shock_tube}
bin=${SPH_BIN:-build/release/bin}
mkdir -p "$out"
"$bin/sph" ic sod --particles 1440 --out "$out/sod.hdf5"
cd "$out" && "$OLDPWD/$bin/sph" run "$OLDPWD/examples/sod_shock_tube/params.yml"
