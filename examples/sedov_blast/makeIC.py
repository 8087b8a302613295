#!/usr/bin/env python3
"""Initial conditions of the 3-D Sedov blast, written the way a SWIFT user writes them (h5py):

  makeIC.py [FILE] [N]     default sedov.hdf5, N = 32

N^3 particles on a cubic lattice in the periodic unit box, rho0 = 1, at rest, pressure
p0 = 1e-6 (gamma = 5/3), and E = 1 shared equally by the particles within 2 dx of the centre.
Single-precision fields, integer ParticleIDs, a scalar BoxSize, no Dimension attribute (3-D) and
no HydroScheme group, as SWIFT's own example scripts produce. Then:

  sph run examples/sedov_blast/params.yml --out output/sph_sedov
"""
import sys

import h5py
import numpy as np

GAMMA, E0, RHO0, P0 = 5.0 / 3.0, 1.0, 1.0, 1e-6


def write_ic(path, n):
    dx = 1.0 / n
    g = (np.arange(n) + 0.5) * dx
    x, y, z = np.meshgrid(g, g, g, indexing="ij")
    pos = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    m = RHO0 / n**3
    u = np.full(len(pos), P0 / ((GAMMA - 1) * RHO0))
    r = np.linalg.norm(pos - 0.5, axis=1)
    hot = r < 2 * dx
    u[hot] += E0 / (hot.sum() * m)
    with h5py.File(path, "w") as f:
        h = f.create_group("Header")
        h.attrs["BoxSize"] = 1.0
        h.attrs["NumPart_ThisFile"] = np.array([len(pos), 0, 0, 0, 0, 0], dtype=np.uint32)
        h.attrs["NumPart_Total"] = np.array([len(pos), 0, 0, 0, 0, 0], dtype=np.uint32)
        h.attrs["NumPart_Total_HighWord"] = np.zeros(6, dtype=np.uint32)
        h.attrs["MassTable"] = np.zeros(6)
        h.attrs["Time"] = 0.0
        h.attrs["NumFilesPerSnapshot"] = 1
        h.attrs["Flag_Entropy_ICs"] = 0
        p = f.create_group("PartType0")
        p.create_dataset("Coordinates", data=pos.astype(np.float32))
        p.create_dataset("Velocities", data=np.zeros_like(pos, dtype=np.float32))
        p.create_dataset("Masses", data=np.full(len(pos), m, dtype=np.float32))
        p.create_dataset("SmoothingLength", data=np.full(len(pos), 1.2348 * dx, dtype=np.float32))
        p.create_dataset("InternalEnergy", data=u.astype(np.float32))
        p.create_dataset("ParticleIDs", data=np.arange(1, len(pos) + 1, dtype=np.int64))
    print(f"wrote {path}: {len(pos)} particles, E = {E0} in {hot.sum()} of them")


if __name__ == "__main__":
    write_ic(sys.argv[1] if len(sys.argv) > 1 else "sedov.hdf5", int(sys.argv[2]) if len(sys.argv) > 2 else 32)
