#!/bin/sh
# Initial conditions and run, as SWIFT's examples do (from the repository root; the release build):
#   sh examples/gresho_vortex/run.sh [OUTPUT_DIR]
set -e
out=${1:-output/sph_gresho_vortex}
bin=${SPH_BIN:-build/release/bin}
mkdir -p "$out"
"$bin/sph" ic gresho --n 64 --out "$out/gresho.hdf5"
cd "$out" && "$OLDPWD/$bin/sph" run "$OLDPWD/examples/gresho_vortex/params.yml"
