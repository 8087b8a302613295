#!/bin/sh
# Initial conditions (an h5py script, as SWIFT users write them) and run, from the repository
# root with the release build:
#   sh examples/sedov_blast/run.sh [OUTPUT_DIR]
set -e
out=${1:-output/sph_sedov_blast}
bin=${SPH_BIN:-build/release/bin}
mkdir -p "$out"
/usr/bin/python3 examples/sedov_blast/makeIC.py "$out/sedov.hdf5" 32
cd "$out" && "$OLDPWD/$bin/sph" run "$OLDPWD/examples/sedov_blast/params.yml"
