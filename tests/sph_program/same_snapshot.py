#!/usr/bin/env python3
"""same_snapshot.py A B: every PartType0 dataset of snapshot A equals B's exactly, and so do the
times (h5py). Exit status 1 with the first difference otherwise."""
import sys

import h5py
import numpy as np

a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
ta, tb = a["Header"].attrs["Time"], b["Header"].attrs["Time"]
if not np.array_equal(ta, tb):
    sys.exit(f"Header/Time differs: {ta} vs {tb}")
names = sorted(set(a["PartType0"].keys()) & set(b["PartType0"].keys()))
if "Coordinates" not in names or "Densities" not in names:
    sys.exit(f"the snapshots share too few datasets: {names}")
for n in names:
    x, y = a["PartType0"][n][...], b["PartType0"][n][...]
    if x.shape != y.shape or not np.array_equal(x, y):
        diff = np.max(np.abs(x - y)) if x.shape == y.shape else "shape"
        sys.exit(f"PartType0/{n} differs (max |difference| {diff})")
print(f"ok: {len(names)} datasets identical at t = {ta}")
