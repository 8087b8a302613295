#!/usr/bin/env python3
"""faults.py SPH WORKDIR CASE [--runs N] [--seed S]: faults during `sph run` on a small Sod tube
(200 particles to t = 0.05, a snapshot every 0.01), each case a ctest entry (tests/ctest_faults.cmake).

  signals             SIGTERM and SIGINT (alternately) at random moments of N runs: each exits 4
                      with a readable restart snapshot (or 0 if it had finished), and the restart
                      continues to a final snapshot bit-identical to the uninterrupted run's
  kill9               SIGKILL at random moments of N runs with a snapshot every 0.002: every
                      snapshot under a final name opens and passes the reader's checks
                      (`sph info`: readable: yes); a write cut short leaves only a hidden temporary
  disk-full-snapshot  RLIMIT_FSIZE lowered (prlimit) after the second snapshot: the next write fails,
                      status 5 naming the file and the last complete snapshot; nothing half-written;
                      --restart from that snapshot ends bit-identical to the uninterrupted run
  disk-full-restart   RLIMIT_FSIZE lowered, then SIGINT: the restart write fails, status 5; nothing
                      half-written
  unwritable          the output directory made read-only mid-run (the run as an unprivileged user
                      when the test runs as root, for whom permissions do not apply): status 5,
                      the snapshots before it intact
  read-only           a read-only output directory at start: status 2, one line naming --out,
                      nothing written, before the first step

The moments are drawn from random.Random(seed), so a failing run repeats with the same seed.
h5py (Debian's python3-h5py) compares the snapshots."""
import argparse
import os
import random
import re
import resource
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLE_PARAMS = os.path.join(HERE, "..", "..", "examples", "sod_shock_tube", "params.yml")
NOBODY = 65534


def fail(msg):
    sys.exit(f"FAIL: {msg}")


def same_snapshot(a, b):
    """None when every PartType0 dataset and Header/Time of a and b are equal, else the difference."""
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        if not np.array_equal(fa["Header"].attrs["Time"], fb["Header"].attrs["Time"]):
            return f"Header/Time {fa['Header'].attrs['Time']} vs {fb['Header'].attrs['Time']}"
        names = sorted(set(fa["PartType0"].keys()) | set(fb["PartType0"].keys()))
        for n in names:
            if n not in fa["PartType0"] or n not in fb["PartType0"]:
                return f"PartType0/{n} is in one file only"
            if not np.array_equal(fa["PartType0"][n][...], fb["PartType0"][n][...]):
                return f"PartType0/{n} differs"
    return None


class Scene:
    """The IC file, parameter files and the uninterrupted reference run, in workdir."""

    def __init__(self, sph, workdir):
        self.sph, self.dir = sph, workdir
        shutil.rmtree(workdir, ignore_errors=True)
        os.makedirs(workdir)
        os.chmod(workdir, 0o755)
        self.ic = os.path.join(workdir, "ic.hdf5")
        self.check([sph, "ic", "sod", "--particles", "200", "--out", self.ic])
        os.chmod(self.ic, 0o644)
        with open(EXAMPLE_PARAMS) as f:
            base = f.read()
        base = base.replace("time_end: 0.2", "time_end: 0.05").replace("file_name: sod.hdf5", f"file_name: {self.ic}")
        self.params = self.write("p.yml", base.replace("delta_time: 0.1", "delta_time: 0.01"))
        self.params_many = self.write("many.yml", base.replace("delta_time: 0.1", "delta_time: 0.002"))
        self.params_last = self.write("last.yml", base.replace("delta_time: 0.1", "delta_time: 0.01")
                                      .replace("time_first: 0", "time_first: 0.05"))
        t0 = time.monotonic()
        self.check(self.run_args(self.params, "ref"))
        self.wall = time.monotonic() - t0
        self.final = os.path.join(workdir, "ref", "sod_0005.hdf5")
        if not os.path.isfile(self.final):
            fail(f"the reference run wrote no {self.final}")

    def write(self, name, text):
        path = os.path.join(self.dir, name)
        with open(path, "w") as f:
            f.write(text)
        os.chmod(path, 0o644)
        return path

    def out(self, name):
        return os.path.join(self.dir, name)

    def run_args(self, params, out, *extra):
        return [self.sph, "run", params, "--out", self.out(out), "--threads", "1", *extra]

    def check(self, args):
        r = subprocess.run(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, cwd=self.dir)
        if r.returncode != 0:
            fail(f"{' '.join(args)}: status {r.returncode}: {r.stderr}")

    def readable(self, path):
        r = subprocess.run([self.sph, "info", path], capture_output=True, text=True)
        return r.returncode == 0 and "readable: yes" in r.stdout

    def start(self, params, out, user=None, wait_for="used_parameters.yml"):
        """Start a run; return it once `wait_for` exists in its output directory (the signal
        handlers are in place by then)."""
        args = self.run_args(params, out)
        if user is not None:
            args = ["setpriv", f"--reuid={user}", f"--regid={user}", "--clear-groups", *args]
        p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, cwd=self.dir)
        marker = os.path.join(self.out(out), wait_for)
        deadline = time.monotonic() + 60
        while not os.path.exists(marker):
            if p.poll() is not None or time.monotonic() > deadline:
                break
            time.sleep(0.0005)
        return p


def snapshots(directory):
    """The files under a final name, and the temporaries a write cut short left."""
    names = sorted(os.listdir(directory)) if os.path.isdir(directory) else []
    final = [n for n in names if n.endswith(".hdf5") and not n.startswith(".")]
    temps = [n for n in names if n.startswith(".") and ".tmp-" in n]
    return final, temps


def one_error_line(stderr, pattern):
    """The one line of the program's own on stderr (the progress meter's lines aside)."""
    lines = [l for l in stderr.splitlines() if l.startswith("sph:")]
    if len(lines) != 1 or not re.search(pattern, lines[0]):
        fail(f"expected one stderr line matching {pattern!r}, got: {stderr!r}")
    return lines[0]


def case_signals(s, runs, rng):
    finished = interrupted = 0
    for i in range(runs):
        sig = signal.SIGTERM if i % 2 == 0 else signal.SIGINT
        out = f"sig{i}"
        p = s.start(s.params, out)
        time.sleep(rng.uniform(0, 0.7 * s.wall))
        try:
            p.send_signal(sig)
        except ProcessLookupError:
            pass
        _, err = p.communicate()
        if p.returncode == 0:
            finished += 1
            diff = same_snapshot(os.path.join(s.out(out), "sod_0005.hdf5"), s.final)
            if diff:
                fail(f"run {i}: finished, but its final snapshot differs from the reference: {diff}")
            continue
        if p.returncode != 4:
            fail(f"run {i} ({sig.name}): status {p.returncode}, expected 4: {err}")
        interrupted += 1
        m = re.search(r"restart snapshot written to (\S+)", err)
        if not m:
            fail(f"run {i}: no restart path in: {err}")
        restart = m.group(1)
        if not s.readable(restart):
            fail(f"run {i}: the restart snapshot {restart} is not readable")
        final, temps = snapshots(s.out(out))
        numbered = [n for n in final if re.match(r"sod_\d{4}\.hdf5$", n)]
        if numbered and not s.readable(os.path.join(s.out(out), numbered[-1])):
            fail(f"run {i}: the last snapshot {numbered[-1]} is not readable")
        if temps:
            fail(f"run {i}: temporary files left after an orderly stop: {temps}")
        s.check(s.run_args(s.params, out + "_continued", "--restart", restart))
        last = os.path.join(s.out(out + "_continued"), "sod_0005.hdf5")
        if not os.path.exists(last):
            # Stopped on the last step: the run wrote its final snapshot before it stopped, and
            # the restart, already at t_end, had nothing left to write.
            last = os.path.join(s.out(out), "sod_0005.hdf5")
            if not os.path.exists(last):
                fail(f"run {i} ({sig.name}): neither the run nor its restart wrote sod_0005.hdf5")
        diff = same_snapshot(last, s.final)
        if diff:
            fail(f"run {i} ({sig.name}): the restart does not continue bit for bit: {diff}")
    print(f"ok: {runs} runs ({interrupted} interrupted and continued bit for bit, {finished} finished first)")


def case_kill9(s, runs, rng):
    t0 = time.monotonic()
    s.check(s.run_args(s.params_many, "many_ref"))
    wall = time.monotonic() - t0
    during_write = checked = 0
    for i in range(runs):
        out = f"kill{i}"
        p = s.start(s.params_many, out)
        time.sleep(rng.uniform(0, wall))
        try:
            p.kill()
        except ProcessLookupError:
            pass
        p.communicate()
        final, temps = snapshots(s.out(out))
        during_write += bool(temps)
        # Every file under a final name is complete: h5py opens each, the engine's reader checks
        # the newest two (the older ones were complete before the newest was begun).
        for n in final:
            try:
                with h5py.File(os.path.join(s.out(out), n), "r") as f:
                    f["PartType0/Coordinates"][...]
            except Exception as e:  # noqa: BLE001 (any failure to open is the finding)
                fail(f"run {i}: {n} under its final name does not open: {e}")
        for n in final[-2:]:
            checked += 1
            if not s.readable(os.path.join(s.out(out), n)):
                fail(f"run {i}: {n} does not pass the reader's checks")
    print(f"ok: {runs} runs killed, {checked} newest snapshots readable, "
          f"{during_write} killed while writing (only a hidden temporary left)")


def lower_fsize(p, limit):
    p.send_signal(signal.SIGSTOP)
    resource.prlimit(p.pid, resource.RLIMIT_FSIZE, (limit, limit))
    return p


def case_disk_full_snapshot(s, rng):
    del rng
    for attempt in range(3):
        out = f"full{attempt}"
        p = s.start(s.params, out, wait_for="sod_0001.hdf5")
        lower_fsize(p, 20000)  # below a snapshot (~120 kB), above statistics.txt
        p.send_signal(signal.SIGCONT)
        _, err = p.communicate()
        if p.returncode == 0:
            continue  # finished before the limit took hold (a loaded machine): again
        if p.returncode != 5:
            fail(f"status {p.returncode}, expected 5: {err}")
        line = one_error_line(err, r"output failed during the run: .*sod_\d{4}\.hdf5.*File too large")
        m = re.search(r"the last complete snapshot is (\S+);", line)
        if not m:
            fail(f"no last complete snapshot named in: {line}")
        final, temps = snapshots(s.out(out))
        if temps:
            fail(f"temporary files left behind: {temps}")
        for n in final:
            if not s.readable(os.path.join(s.out(out), n)):
                fail(f"{n} is not readable")
        last = m.group(1)
        if os.path.basename(last) != final[-1]:
            fail(f"the message names {last} but the newest file is {final[-1]}")
        s.check(s.run_args(s.params, out + "_continued", "--restart", last))
        diff = same_snapshot(os.path.join(s.out(out + "_continued"), "sod_0005.hdf5"), s.final)
        if diff:
            fail(f"the restart from {last} does not continue bit for bit: {diff}")
        print(f"ok: status 5 '{line}'; {len(final)} snapshot(s) intact; the restart continues bit for bit")
        return
    fail("three runs finished before the file-size limit took hold")


def case_disk_full_restart(s, rng):
    del rng
    out = "full_restart"
    p = s.start(s.params_last, out)
    lower_fsize(p, 20000)
    p.send_signal(signal.SIGINT)
    p.send_signal(signal.SIGCONT)
    _, err = p.communicate()
    if p.returncode != 5:
        fail(f"status {p.returncode}, expected 5: {err}")
    line = one_error_line(err, r"output failed during the run: .*sod_restart\.hdf5.*File too large")
    final, temps = snapshots(s.out(out))
    if final or temps:
        fail(f"files left behind: {final + temps}")
    print(f"ok: status 5 '{line}'; no file left")


def wait_stopped(p):
    """Return once the process has stopped (state T in /proc), or has ended."""
    deadline = time.monotonic() + 10
    while p.poll() is None and time.monotonic() < deadline:
        try:
            with open(f"/proc/{p.pid}/stat") as f:
                if f.read().rsplit(")", 1)[1].split()[0] in ("T", "t"):
                    return
        except OSError:
            return
        time.sleep(0.0005)


def run_user():
    return NOBODY if os.geteuid() == 0 else None


def case_unwritable(s, rng):
    del rng
    user = run_user()
    # The directory changes between two writes. A run stopped with a temporary file open is
    # part-way through a write (the rename would fail, and the temporary could not be removed
    # from a read-only directory): that attempt runs on untouched, as does one that finished
    # before the stop, and the next attempt tries again.
    for attempt in range(10):
        name = f"unwritable{attempt}"
        out = s.out(name)
        os.makedirs(out)
        if user is not None:
            os.chown(out, user, user)
        p = s.start(s.params, name, user=user, wait_for="sod_0001.hdf5")
        p.send_signal(signal.SIGSTOP)
        wait_stopped(p)
        between_writes = not snapshots(out)[1]
        if between_writes:
            os.chmod(out, 0o555)
        p.send_signal(signal.SIGCONT)
        _, err = p.communicate()
        os.chmod(out, 0o755)
        if between_writes and p.returncode != 0:
            break
    else:
        fail("in 10 attempts no run was stopped between two writes before it finished")
    if p.returncode != 5:
        fail(f"status {p.returncode}, expected 5: {err}")
    line = one_error_line(err, r"output failed during the run: .*cannot create a file in directory.*Permission denied")
    final, temps = snapshots(out)
    if temps or not final:
        fail(f"expected complete snapshots and no temporaries, got {final} {temps}")
    for n in final:
        if not s.readable(os.path.join(out, n)):
            fail(f"{n} is not readable")
    print(f"ok: status 5 '{line}'; {len(final)} snapshot(s) intact")


def case_read_only(s, rng):
    del rng
    user = run_user()
    out = s.out("read_only")
    os.makedirs(out)
    if user is not None:
        os.chown(out, user, user)
    os.chmod(out, 0o555)
    p = s.start(s.params, "read_only", user=user, wait_for="never")
    _, err = p.communicate()
    os.chmod(out, 0o755)
    if p.returncode != 2:
        fail(f"status {p.returncode}, expected 2: {err}")
    line = one_error_line(err, r"--out: .*read_only' is not writable")
    if os.listdir(out):
        fail(f"files written into the read-only directory: {os.listdir(out)}")
    print(f"ok: status 2 '{line}'; nothing written")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("sph")
    ap.add_argument("workdir")
    ap.add_argument("case", choices=["signals", "kill9", "disk-full-snapshot", "disk-full-restart", "unwritable",
                                     "read-only"])
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--seed", type=int, default=18)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    s = Scene(os.path.abspath(a.sph), os.path.abspath(a.workdir))
    if a.case == "signals":
        case_signals(s, a.runs, rng)
    elif a.case == "kill9":
        case_kill9(s, a.runs, rng)
    else:
        {"disk-full-snapshot": case_disk_full_snapshot, "disk-full-restart": case_disk_full_restart,
         "unwritable": case_unwritable, "read-only": case_read_only}[a.case](s, rng)


if __name__ == "__main__":
    main()
