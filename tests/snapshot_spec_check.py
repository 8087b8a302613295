#!/usr/bin/env python3
"""Check freshly written snapshots against docs/snapshot-format.md with h5py, every dataset and attribute.

    snapshot_spec_check.py WRITER OUTDIR

runs WRITER OUTDIR (tests/write_test_snapshot.cpp), then opens each file it wrote and checks the
layout (groups, attribute names, types and shapes, fixed-length strings, dataset shapes and unit
exponents) and the values, which are recomputed here from the lattice formulas in
write_test_snapshot.cpp, not taken from the file. Exit 0 when all hold, 1 with a list otherwise.
Uses Debian's python3-h5py (scripts/bootstrap.sh installs it).
"""
import math
import subprocess
import sys
from pathlib import Path

try:
    import h5py
    import numpy as np
except ImportError as e:  # a failure, not a skip: the bootstrap installs both
    print(f"snapshot_spec_check: {e}; install python3-h5py and python3-numpy (scripts/bootstrap.sh does)")
    sys.exit(1)

problems = []


def check(cond, what):
    if not cond:
        problems.append(what)
    return cond


# ---- the lattice (tests/write_test_snapshot.cpp) ----------------------------------------------
ETA, GAMMA = 1.2, 5.0 / 3.0
FILES = {"snap_1d.hdf5": (1, 64, False), "snap_2d.hdf5": (2, 24, False),
         "snap_3d.hdf5": (3, 16, False), "snap_3d_gzip.hdf5": (3, 16, True)}
STATE = {"step": 7, "time": 0.125, "dt": 2.0 ** -10, "outputs_written": 3}


def expected_fields(dim, n, ids):
    """The closed-form values for particles with the given ids, vectors padded to 3 columns."""
    idx = np.zeros((ids.size, 3), dtype=np.int64)
    rest = ids.astype(np.int64).copy()
    for d in range(dim):
        idx[:, d] = rest % n
        rest //= n
    x = np.zeros((ids.size, 3))
    x[:, :dim] = (idx[:, :dim] + 0.5) / n
    v = np.zeros_like(x)
    for d in range(dim):
        v[:, d] = (d + 1) / 10.0 + x[:, (d + 1) % dim]
    rho = 1 + 0.5 * np.sin(2 * np.pi * x[:, 0])
    u = 1.5 + x[:, 0]
    p = (GAMMA - 1) * rho * u
    return {
        "Coordinates": x, "Velocities": v, "Accelerations": -x,
        "Masses": np.full(ids.size, 1.0 / n ** dim), "SmoothingLengths": np.full(ids.size, ETA / n),
        "Densities": rho, "InternalEnergies": u, "Pressures": p, "SoundSpeeds": np.sqrt(GAMMA * p / rho),
        "InternalEnergyRates": -x[:, 0], "ViscosityParameters": np.full(ids.size, 0.1),
    }


# Unit exponents (M, L, t, I, T): SNAPSHOT.md's examples, and dimensional analysis for the rest.
EXPONENTS = {
    "Coordinates": (0, 1, 0), "Velocities": (0, 1, -1), "Accelerations": (0, 1, -2), "Masses": (1, 0, 0),
    "SmoothingLengths": (0, 1, 0), "Densities": (1, -3, 0), "Pressures": (1, -1, -2), "SoundSpeeds": (0, 1, -1),
    "GradHCorrections": (0, 0, 0), "ParticleIDs": (0, 0, 0), "InternalEnergies": (0, 2, -2),
    "InternalEnergyRates": (0, 2, -3), "ViscosityParameters": (0, 0, 0), "ViscosityParameterRates": (0, 0, -1),
    "VelocityDivergences": (0, 0, -1), "VelocityCurls": (0, 0, -1), "Potentials": (0, 2, -2),
}
VECTORS = {"Coordinates", "Velocities", "Accelerations"}
UNIT_NAMES = ["Unit mass in cgs (U_M)", "Unit length in cgs (U_L)", "Unit time in cgs (U_t)",
              "Unit current in cgs (U_I)", "Unit temperature in cgs (U_T)"]


def attr_is_fixed_string(obj, name):
    t = obj.attrs.get_id(name).get_type()
    return isinstance(t, h5py.h5t.TypeStringID) and not t.is_variable_str()


def numeric_array(obj, name, length, where, kind="fi"):
    """A numeric attribute stored as a 1-D array of `length` (swiftsimio wants arrays, not scalars)."""
    if not check(name in obj.attrs, f"{where}: attribute '{name}' missing"):
        return None
    a = obj.attrs[name]
    if check(isinstance(a, np.ndarray) and a.shape == (length,),
             f"{where}: '{name}' must be an array of {length}, is {getattr(a, 'shape', type(a))}"):
        check(a.dtype.kind in kind, f"{where}: '{name}' has dtype {a.dtype}, wanted kind {kind}")
        return a
    return None


def fixed_string(obj, name, where):
    if not check(name in obj.attrs, f"{where}: attribute '{name}' missing"):
        return None
    check(attr_is_fixed_string(obj, name), f"{where}: '{name}' must be a FIXED-length string (yt crashes on vlen)")
    value = obj.attrs[name]
    return value.decode() if isinstance(value, bytes) else str(value)


def check_file(path, dim, n, compressed):
    w = path.name
    npart = n ** dim
    with h5py.File(path, "r") as f:
        for g in ["Header", "Units", "InternalCodeUnits", "Policy", "Cosmology", "Parameters", "HydroScheme",
                  "SubgridScheme", "PartType0", "SPH", "SPH/Restart"]:
            check(g in f and isinstance(f[g], h5py.Group), f"{w}: group {g} missing")
        if problems:
            return

        # Every string attribute in the file must be fixed-length (yt).
        def visit(name, obj):
            for a in obj.attrs:
                t = obj.attrs.get_id(a).get_type()
                if isinstance(t, h5py.h5t.TypeStringID):
                    check(not t.is_variable_str(), f"{w}: {name} attribute '{a}' is a variable-length string")
        visit("/", f)
        f.visititems(visit)

        h = f["Header"]
        box = numeric_array(h, "BoxSize", 3, f"{w} Header", "f")
        if box is not None:
            check(np.all(box[:dim] == 1.0), f"{w}: BoxSize {box} (the unit box)")
            check(np.all(box > 0), f"{w}: BoxSize padding must be positive, is {box}")
        t = numeric_array(h, "Time", 1, f"{w} Header", "f")
        check(t is not None and t[0] == 0.125, f"{w}: Time {t}")
        d = numeric_array(h, "Dimension", 1, f"{w} Header", "iu")
        check(d is not None and d[0] == dim, f"{w}: Dimension {d}, expected {dim}")
        z = numeric_array(h, "Redshift", 1, f"{w} Header", "f")
        check(z is not None and z[0] == 0, f"{w}: Redshift {z}")
        a = numeric_array(h, "Scale-factor", 1, f"{w} Header", "f")
        check(a is not None and a[0] == 1, f"{w}: Scale-factor {a}")
        for name in ["NumPart_ThisFile", "NumPart_Total"]:
            c = numeric_array(h, name, 7, f"{w} Header", "iu")
            check(c is not None and list(c) == [npart, 0, 0, 0, 0, 0, 0], f"{w}: {name} {c}")
        c = numeric_array(h, "NumPart_Total_HighWord", 7, f"{w} Header", "iu")
        check(c is not None and not c.any(), f"{w}: NumPart_Total_HighWord {c}")
        mt = numeric_array(h, "MassTable", 7, f"{w} Header", "f")
        check(mt is not None and not mt.any(), f"{w}: MassTable must be zeros (masses per particle), is {mt}")
        nf = numeric_array(h, "NumFilesPerSnapshot", 1, f"{w} Header", "iu")
        check(nf is not None and nf[0] == 1, f"{w}: NumFilesPerSnapshot {nf}")
        fe = numeric_array(h, "Flag_Entropy_ICs", 7, f"{w} Header", "iu")
        check(fe is not None and not fe.any(), f"{w}: Flag_Entropy_ICs {fe}")
        check(fixed_string(h, "Code", f"{w} Header") == "SWIFT", f"{w}: Header/Code must be 'SWIFT'")

        for g in ["Units", "InternalCodeUnits"]:
            for u in UNIT_NAMES:
                val = numeric_array(f[g], u, 1, f"{w} {g}", "f")
                check(val is not None and val[0] == 1.0, f"{w}: {g}/{u} = {val}")
        pol = f["Policy"]
        ci = numeric_array(pol, "cosmological integration", 1, f"{w} Policy", "iu")
        check(ci is not None and ci[0] == 0, f"{w}: cosmological integration {ci}")
        hy = numeric_array(pol, "hydro", 1, f"{w} Policy", "iu")
        check(hy is not None and hy[0] == 1, f"{w}: Policy/hydro {hy}")
        cr = numeric_array(f["Cosmology"], "Cosmological run", 1, f"{w} Cosmology", "iu")
        check(cr is not None and cr[0] == 0, f"{w}: Cosmological run {cr}")
        par = f["Parameters"]
        check(fixed_string(par, "InitialConditions:periodic", f"{w} Parameters") == "1",
              f"{w}: InitialConditions:periodic must be '1' (the lattice is periodic)")
        check(fixed_string(par, "Scene:lattice_n", f"{w} Parameters") == str(n), f"{w}: Scene:lattice_n")
        hs = f["HydroScheme"]
        ai = numeric_array(hs, "Adiabatic index", 1, f"{w} HydroScheme", "f")
        check(ai is not None and abs(ai[0] - GAMMA) < 1e-15, f"{w}: Adiabatic index {ai}")
        check(fixed_string(hs, "Kernel function", f"{w} HydroScheme") == "cubic-spline", f"{w}: Kernel function")
        kg = numeric_array(hs, "Kernel gamma", 1, f"{w} HydroScheme", "f")
        check(kg is not None and kg[0] == 2.0, f"{w}: Kernel gamma {kg} (cubic spline: support = 2 h)")
        ke = numeric_array(hs, "Kernel eta", 1, f"{w} HydroScheme", "f")
        check(ke is not None and ke[0] == ETA, f"{w}: Kernel eta {ke}")
        check(fixed_string(hs, "Viscosity Model", f"{w} HydroScheme"), f"{w}: Viscosity Model empty")
        sph = f["SPH"]
        check(fixed_string(sph, "Engine", f"{w} SPH") == "sph", f"{w}: SPH/Engine")
        check(bool(fixed_string(sph, "Engine version", f"{w} SPH")), f"{w}: SPH/Engine version")
        check(fixed_string(sph, "Scene", f"{w} SPH") == "lattice", f"{w}: SPH/Scene")

        # ---- particle datasets ---------------------------------------------------------------
        gas = f["PartType0"]
        for name in ["Coordinates", "Velocities", "Masses", "SmoothingLengths", "InternalEnergies", "Densities",
                     "Pressures", "ParticleIDs"]:
            check(name in gas, f"{w}: PartType0/{name} missing (SNAPSHOT.md lists it)")
        ids = gas["ParticleIDs"][...]
        check(ids.dtype.kind == "i" and sorted(ids) == list(range(npart)),
              f"{w}: ParticleIDs must be the integers 0..{npart - 1}")
        want = expected_fields(dim, n, ids)
        for name, ds in gas.items():
            where = f"{w} PartType0/{name}"
            if not check(isinstance(ds, h5py.Dataset), f"{where}: not a dataset"):
                continue
            shape = (npart, 3) if name in VECTORS else (npart,)
            check(ds.shape == shape, f"{where}: shape {ds.shape}, expected {shape}")
            check(ds.dtype == (np.int64 if name == "ParticleIDs" else np.float64), f"{where}: dtype {ds.dtype}")
            check((ds.compression == "gzip" and ds.shuffle) if compressed else ds.compression is None,
                  f"{where}: compression {ds.compression}, shuffle {ds.shuffle}")
            check(ds.fletcher32, f"{where}: no Fletcher-32 checksum (corruption would go unnoticed)")
            exps = EXPONENTS.get(name)
            check(exps is not None, f"{where}: dataset not in the spec check's list")
            for k, unit in enumerate(["M", "L", "t", "I", "T"]):
                e = numeric_array(ds, f"U_{unit} exponent", 1, where, "f")
                expect = exps[k] if exps and k < 3 else 0.0
                check(e is not None and e[0] == expect, f"{where}: U_{unit} exponent {e}, expected {expect}")
            for s in ["a-scale exponent", "h-scale exponent"]:
                e = numeric_array(ds, s, 1, where, "f")
                check(e is not None and e[0] == 0, f"{where}: {s} {e}")
            check(bool(fixed_string(ds, "Description", where)), f"{where}: Description")
            if name in want:
                data = ds[...]
                check(np.allclose(data, want[name], rtol=1e-14, atol=1e-15),
                      f"{where}: values differ from the lattice formula (max |diff| "
                      f"{np.max(np.abs(data - want[name])):.3g})")
            if name in VECTORS and dim < 3:
                check(not ds[:, dim:].any(), f"{where}: padding columns {dim}..2 must be zero")
        # The convention: support radius = Kernel gamma x SmoothingLengths = 2 eta / n here.
        if kg is not None:
            check(np.allclose(kg[0] * gas["SmoothingLengths"][...], 2 * ETA / n, rtol=1e-15),
                  f"{w}: Kernel gamma x SmoothingLengths is not the cubic spline's support 2 h")

        # ---- restart group ------------------------------------------------------------------
        r = f["SPH/Restart"]
        for key, value in STATE.items():
            a = numeric_array(r, key, 1, f"{w} SPH/Restart", "iu" if isinstance(value, int) else "f")
            check(a is not None and a[0] == value, f"{w}: SPH/Restart/{key} = {a}, expected {value}")
        fields = fixed_string(r, "Fields", f"{w} SPH/Restart").split()
        check(fields == ["x", "v", "a", "m", "h", "rho", "p", "cs", "omega", "id", "u", "du", "alpha", "dalpha",
                         "divv", "curlv"], f"{w}: SPH/Restart Fields {fields}")
        # Every restart field is a hard link to a PartType0 dataset: same object, no copy.
        targets = {h5py.h5o.get_info(gas[k].id).addr for k in gas}
        for k in fields:
            check(k in r["Fields"] and h5py.h5o.get_info(r["Fields"][k].id).addr in targets,
                  f"{w}: SPH/Restart/Fields/{k} is not a link to a PartType0 dataset")


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    writer, out = sys.argv[1], Path(sys.argv[2])
    subprocess.run([writer, str(out)], check=True)
    for name, (dim, n, compressed) in FILES.items():
        check_file(out / name, dim, n, compressed)
    # Compression is lossless: the gzip file holds the same numbers as the plain one.
    with h5py.File(out / "snap_3d.hdf5") as a, h5py.File(out / "snap_3d_gzip.hdf5") as b:
        for k in a["PartType0"]:
            check(np.array_equal(a["PartType0"][k][...], b["PartType0"][k][...]), f"gzip changed PartType0/{k}")
        check((out / "snap_3d_gzip.hdf5").stat().st_size < (out / "snap_3d.hdf5").stat().st_size,
              "the gzip snapshot is not smaller")
    for p in problems:
        print("FAIL:", p)
    print(f"snapshot_spec_check: {len(FILES)} files, {len(problems)} problems (h5py {h5py.__version__})")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
