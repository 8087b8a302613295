#!/usr/bin/env python3
"""The Sedov blast the way a SWIFT user sets it up (tests/ctest_sph_program.cmake): the initial
conditions from examples/sedov_blast/makeIC.py, the run from examples/sedov_blast/params.yml.

  swift_sedov.py check RUN EXAMPLE T N
                                  the shock radius of snapshot RUN (the `sph run` of that file) is
                                  as close to Sedov-Taylor's R(T) as the sedov_blast example's
                                  snapshot EXAMPLE at the same N is, give or take half a lattice
                                  spacing (the shock's resolution)

The shock radius is where the shell-averaged density peaks (shells dx/2 wide, the peak refined by
a parabola through it and its neighbours), measured the same way on both snapshots.
"""
import sys

import h5py
import numpy as np

E0, RHO0 = 1.0, 1.0
XI0 = 1.15167  # Sedov-Taylor constant for gamma = 5/3 in 3-D (Kamm & Timmes 2007, table)


def shock_radius(path, n):
    with h5py.File(path, "r") as f:
        pos = f["PartType0/Coordinates"][...].astype(float)
        rho = f["PartType0/Densities"][...].astype(float)
        t = float(np.ravel(f["Header"].attrs["Time"])[0])
    d = pos - 0.5
    d -= np.round(d)  # periodic unit box
    r = np.linalg.norm(d, axis=1)
    dr = 0.5 / n
    k = (r / dr).astype(int)
    kmax = int(0.5 / dr)
    sums = np.bincount(k, weights=rho, minlength=kmax + 1)[:kmax]
    counts = np.bincount(k, minlength=kmax + 1)[:kmax]
    prof = np.where(counts > 0, sums / np.maximum(counts, 1), 0)
    i = int(np.argmax(prof))
    if 0 < i < kmax - 1:
        a, b, c = prof[i - 1], prof[i], prof[i + 1]
        den = a - 2 * b + c
        off = 0.5 * (a - c) / den if den != 0 else 0.0
    else:
        off = 0.0
    return (i + 0.5 + off) * dr, t


def check(run, example, t_end, n):
    exact = XI0 * (E0 * t_end**2 / RHO0) ** 0.2
    r_run, t_run = shock_radius(run, n)
    r_ex, t_ex = shock_radius(example, n)
    if abs(t_run - t_end) > 1e-12 or abs(t_ex - t_end) > 1e-12:
        sys.exit(f"snapshot times {t_run}, {t_ex}, expected {t_end}")
    bound = abs(r_ex - exact) + 0.5 / n
    print(f"R exact {exact:.5f}; sph run {r_run:.5f} (off {r_run - exact:+.5f}); "
          f"sedov_blast {r_ex:.5f} (off {r_ex - exact:+.5f}); bound {bound:.5f}")
    if abs(r_run - exact) > bound:
        sys.exit("the sph run's shock radius is further from Sedov-Taylor than the bound")


if __name__ == "__main__":
    check(sys.argv[2], sys.argv[3], float(sys.argv[4]), int(sys.argv[5]))
