#!/usr/bin/env python3
"""long_run.py PROGRAM WORKDIR [--args "..."] [--snapshots K] [--restart-from k] [--rss-growth G] [--rss-slack-kib S]:
a run with snapshots on a schedule, and the same run restarted from one of its snapshots.

  1. PROGRAM ARGS --snapshots K --out WORKDIR/straight, its resident memory (VmRSS of
     /proc/PID/status) sampled every 0.1 s. The largest RSS of the second half of the run may
     exceed the largest of the first half (its first tenth left out: start-up, the first tree and
     neighbour buffers) by at most G (default 0.01 = 1 %) plus S KiB (default 0): memory that grows
     step by step shows. S is for small runs, where the one-off growth of the allocator's
     per-thread arenas and HDF5's caches (a few hundred KiB, seen at random moments) exceeds 1 %.
  2. PROGRAM ARGS --snapshots K --out WORKDIR/restarted --restart WORKDIR/straight/snapshot_k:
     its final snapshot equals the straight run's, every PartType0 dataset and Header/Time bit
     for bit (h5py).
Both runs must exit 0: under AddressSanitizer (the asan preset, ASAN_OPTIONS=detect_leaks=1) a
leak at exit is a non-zero status. Prints one JSON line: program, args, samples, rss_kib_first,
rss_kib_max, rss_growth, restart_identical, wall_s.

  long_run.py build/ci/bin/kelvin_helmholtz /tmp/lr --args "--n 256 --t-end 1.5 --threads 2" --snapshots 6
  long_run.py build/ci/bin/evrard_collapse /tmp/lr --args "--n 10000 --t-end 3 --threads 2" --snapshots 15
are the runs issue 18 names; the ctest case (tests/ctest_faults.cmake) is a small one."""
import argparse
import json
import os
import shlex
import shutil
import subprocess
import sys
import time

from faults import same_snapshot  # tests/faults/faults.py, beside this script


def rss_kib(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return None


def run_sampled(cmd, log):
    samples = []
    with open(log, "w") as out:
        p = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT)
        while p.poll() is None:
            r = rss_kib(p.pid)
            if r is not None:
                samples.append(r)
            time.sleep(0.1)
    return p.returncode, samples


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("program")
    ap.add_argument("workdir")
    ap.add_argument("--args", default="")
    ap.add_argument("--snapshots", type=int, default=4)
    ap.add_argument("--restart-from", type=int, default=None, help="snapshot index (default K/2)")
    ap.add_argument("--rss-growth", type=float, default=0.01)
    ap.add_argument("--rss-slack-kib", type=int, default=0,
                    help="one-off growth allowed on top (the allocator's arenas for the OpenMP threads, HDF5's "
                         "caches: a few hundred KiB, which is more than 1 %% of a small run)")
    a = ap.parse_args()
    k = a.restart_from if a.restart_from is not None else a.snapshots // 2
    if not 0 < k < a.snapshots:
        sys.exit(f"FAIL: --restart-from {k} must lie strictly between 0 and --snapshots {a.snapshots}")
    shutil.rmtree(a.workdir, ignore_errors=True)
    os.makedirs(a.workdir)
    base = [a.program] + shlex.split(a.args) + ["--snapshots", str(a.snapshots)]
    straight, restarted = os.path.join(a.workdir, "straight"), os.path.join(a.workdir, "restarted")
    t0 = time.time()
    code, samples = run_sampled(base + ["--out", straight], os.path.join(a.workdir, "straight.log"))
    wall = time.time() - t0
    if code != 0:
        sys.exit(f"FAIL: the straight run exited {code} (log: {a.workdir}/straight.log)")
    if len(samples) < 10:
        sys.exit(f"FAIL: {len(samples)} RSS samples: the run is too short to judge its memory (make it longer)")
    n = len(samples)
    first, peak = max(samples[n // 10 : n // 2]), max(samples[n // 2 :])
    growth = peak / first - 1
    snap = lambda d, i: os.path.join(d, f"snapshot_{i:04d}.hdf5")
    code = subprocess.run(base + ["--out", restarted, "--restart", snap(straight, k)],
                          stdout=open(os.path.join(a.workdir, "restarted.log"), "w"), stderr=subprocess.STDOUT).returncode
    if code != 0:
        sys.exit(f"FAIL: the restarted run exited {code} (log: {a.workdir}/restarted.log)")
    diff = same_snapshot(snap(straight, a.snapshots), snap(restarted, a.snapshots))
    print(json.dumps({"program": os.path.basename(a.program), "args": a.args, "snapshots": a.snapshots,
                      "restart_from": k, "samples": len(samples), "rss_kib_first_half": first, "rss_kib_second_half": peak,
                      "rss_growth": round(growth, 5), "restart_identical": diff is None, "wall_s": round(wall, 2)}))
    if peak > first * (1 + a.rss_growth) + a.rss_slack_kib:
        sys.exit(f"FAIL: resident memory grew by {100 * growth:.2f} % from the first half of the run to the second "
                 f"({first} -> {peak} KiB), more than {100 * a.rss_growth:.2f} % + {a.rss_slack_kib} KiB")
    if diff:
        sys.exit(f"FAIL: restarted from snapshot {k}, the final snapshot differs: {diff}")


if __name__ == "__main__":
    main()
