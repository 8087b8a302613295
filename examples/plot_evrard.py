#!/usr/bin/env python3
"""Draw the Evrard collapse's radial profiles (density, radial velocity, pressure, entropy) at
the outputs nearest the given times, from the profile CSVs evrard_collapse writes.

    evrard_collapse --n 10000 --t-end 3 --snapshots 15 --out output/evrard
    plot_evrard.py output/evrard [--times 0.8] [--out output/evrard/evrard_profiles.png]

DIR/profile_NNNN.csv: a line "# t = T", a header r,rho,v_r,p,entropy,mass, and one row per
radial bin (mass-weighted means; src/apps/evrard_collapse.cpp). t = 0.8 is the comparison time
of the literature (Evrard 1988, MNRAS 235, 911). Prints the path of the picture. Needs numpy
and matplotlib (Debian's python3-numpy, python3-matplotlib).
"""
import argparse
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_profile(path):
    with open(path) as f:
        first = f.readline()
        if not first.startswith("# t ="):
            raise ValueError(f"{path}: the first line is not '# t = ...'")
        t = float(first.split("=", 1)[1])
        header = [h.strip() for h in f.readline().split(",")]
        data = np.loadtxt(f, delimiter=",", ndmin=2)
    need = ["r", "rho", "v_r", "p", "entropy"]
    missing = [k for k in need if k not in header]
    if missing:
        raise ValueError(f"{path}: columns {missing} missing (header {header})")
    return t, {k: data[:, header.index(k)] for k in need}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", help="the --out directory of evrard_collapse")
    ap.add_argument("--times", default="0.8", help="times to draw (the nearest output each), comma separated")
    ap.add_argument("--out", help="picture file (default DIR/evrard_profiles.png)")
    ap.add_argument("--title", default="Evrard collapse (SPH, self-gravity)")
    args = ap.parse_args()
    files = sorted(glob.glob(os.path.join(args.dir, "profile_*.csv")))
    if not files:
        sys.exit(f"plot_evrard: error: {args.dir}: no profile_NNNN.csv files")
    try:
        profiles = [read_profile(p) for p in files]
        times = [float(t) for t in args.times.split(",")]
    except ValueError as e:
        sys.exit(f"plot_evrard: error: {e}")
    chosen = []
    for t in times:
        k = min(range(len(profiles)), key=lambda i: abs(profiles[i][0] - t))
        if k not in chosen:
            chosen.append(k)
    fig, axes = plt.subplots(2, 2, figsize=(9, 7), sharex=True)
    panels = [("rho", r"$\rho$", True), ("v_r", r"$v_r$", False), ("p", r"$p$", True),
              ("entropy", r"$p/\rho^\gamma$", True)]
    for ax, (key, label, logy) in zip(axes.flat, panels):
        for k in chosen:
            t, d = profiles[k]
            ax.plot(d["r"], d[key], marker=".", ms=3, lw=1, label=f"t = {t:.3g}")
        ax.set_xscale("log")
        if logy:
            ax.set_yscale("log")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("r")
    axes[0, 0].legend()
    fig.suptitle(args.title)
    fig.tight_layout()
    out = args.out or os.path.join(args.dir, "evrard_profiles.png")
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main()
