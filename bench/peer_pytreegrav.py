#!/usr/bin/env python3
"""pytreegrav (PyPI: a numba Barnes-Hut tree with cubic-spline kernel softening) timed on the
particles bench_gravity wrote, with its error measured against the same direct sum.

    bench_gravity --n 1e5 --dist plummer --theta 0.7 --write-particles /tmp/grav
    build/peer-venv/bin/python bench/peer_pytreegrav.py /tmp/grav_plummer_100000.bin --theta 0.5,0.7

The environment: bench/make_peer_venv.sh (pytreegrav and its numba from PyPI, installed once).
The file's layout is in bench_gravity.cpp (--write-particles). pytreegrav's softening argument
is the support radius of the M4 cubic spline, so it gets 2 h, the support of bench_gravity's
kernel h: both codes then use the same softened law. Each measurement is the best of --repeat
calls of pytreegrav.Accel(method="tree", quadrupole=True, parallel=False), tree construction
included, after one untimed call that compiles numba's functions. Errors
|a - a_direct| / |a_direct| on bench_gravity's sample, percentiles as bench_gravity takes them.
bytes_per_particle: the numpy arrays of pytreegrav's tree and the output, per particle.
One JSON object per line with bench_gravity's keys (code "pytreegrav").
"""
import argparse
import json
import os
import sys
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402


def read_particles(path):
    with open(path, "rb") as f:
        if f.read(8) != b"SPHGRAV1":
            sys.exit(f"peer_pytreegrav: error: {path}: not a bench_gravity particle file (no SPHGRAV1 magic)")
        n, ns = np.fromfile(f, dtype="<u8", count=2)
        eps, h = np.fromfile(f, dtype="<f8", count=2)
        x = np.fromfile(f, dtype="<f8", count=3 * int(n)).reshape(3, int(n)).T.copy()
        m = np.fromfile(f, dtype="<f8", count=int(n))
        sample = np.fromfile(f, dtype="<u8", count=int(ns)).astype(np.int64)
        exact = np.fromfile(f, dtype="<f8", count=3 * int(ns)).reshape(3, int(ns)).T.copy()
        if len(m) != n or len(sample) != ns or exact.shape != (ns, 3):
            sys.exit(f"peer_pytreegrav: error: {path}: file is truncated")
    return int(n), float(eps), float(h), x, m, sample, exact


def tree_bytes(tree):
    total = 0
    for name in dir(tree):
        if name.startswith("_"):
            continue
        try:
            v = getattr(tree, name)
        except Exception:
            continue
        if isinstance(v, np.ndarray):
            total += v.nbytes
    return total


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("file", help="particle file written by bench_gravity --write-particles")
    ap.add_argument("--theta", default="0.7", help="opening angles, comma separated")
    ap.add_argument("--repeat", type=int, default=3, help="timed calls per theta (the best is kept)")
    ap.add_argument("--dist", default=None, help="the dist key of the output (default: from the file name)")
    args = ap.parse_args()
    if args.repeat < 1:
        sys.exit("peer_pytreegrav: error: --repeat must be at least 1")
    try:
        thetas = [float(t) for t in args.theta.split(",")]
    except ValueError:
        sys.exit(f"peer_pytreegrav: error: --theta '{args.theta}' is not a comma-separated list of numbers")
    try:
        import pytreegrav
    except ImportError:
        sys.exit("peer_pytreegrav: error: pytreegrav is not installed here: run bench/make_peer_venv.sh and use its python")

    from importlib.metadata import version as package_version
    version = package_version("pytreegrav")
    n, eps, h, x, m, sample, exact = read_particles(args.file)
    dist = args.dist
    if dist is None:
        base = os.path.basename(args.file)
        dist = "plummer" if "plummer" in base else "uniform-sphere" if "uniform-sphere" in base else "unknown"
    soft = np.full(n, 2.0 * h)
    # compile numba's functions once, untimed, on a small subset
    k = min(n, 2000)
    pytreegrav.Accel(x[:k], m[:k], soft[:k], theta=thetas[0], method="tree", quadrupole=True, parallel=False)
    for theta in thetas:
        best = float("inf")
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            a = pytreegrav.Accel(x, m, soft, theta=theta, method="tree", quadrupole=True, parallel=False)
            best = min(best, time.perf_counter() - t0)
        _, tree = pytreegrav.Accel(x, m, soft, theta=theta, method="tree", quadrupole=True, parallel=False,
                                   return_tree=True)
        err = np.sort(np.linalg.norm(a[sample] - exact, axis=1) / np.linalg.norm(exact, axis=1))
        q = lambda f: float(err[min(len(err) - 1, int(f * len(err)))])  # noqa: E731
        print(json.dumps({
            "code": "pytreegrav", "version": version,
            "dist": dist, "n": n, "theta": theta, "threads": 1, "quadrupole": True,
            "us_per_particle": round(1e6 * best / n, 4),
            "err_p50": float(f"{q(0.5):.4g}"), "err_p99": float(f"{q(0.99):.4g}"), "err_max": float(f"{err[-1]:.4g}"),
            "bytes_per_particle": round((tree_bytes(tree) + a.nbytes) / n, 2),
            "eps": eps, "softening_support": 2.0 * h,
        }), flush=True)


if __name__ == "__main__":
    main()
