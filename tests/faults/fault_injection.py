#!/usr/bin/python3
"""Fault injection for racsim's outputs (docs/reliability.md).

  disk full   a 256 KiB tmpfs filled but for a little, when this test may mount one
              (root), else an LD_PRELOAD library that fails writes with ENOSPC after
              a byte budget (a dynamically linked racsim only; with neither, the part
              is skipped and the test reports skipped): run, sweep and bound exit 4 with the system's reason and
              leave nothing (a sweep keeps its journal of finished runs, and says so);
  read-only   a read-only tmpfs, else the preload's EROFS, else a mode-555 folder (as -o, and as a
              sweep's --keep-runs folder):
              run, sweep, bound and merge exit 4 before any work and leave nothing;
  SIGKILL     `run` killed at random instants leaves no output file, only temporary
              files that the next run in the folder removes; `sweep` (with --keep-runs)
              killed at random instants and resumed gives the uninterrupted sweep's
              summary, with no temporary or journal file left; the workers of a sweep whose
              parent alone is killed, and of a tune sent SIGTERM, end with it.

    /usr/bin/python3 tests/faults/fault_injection.py --racsim build/racsim \
        --preload build/tests/libfault_inject.so --scenario scenarios/thesis/ch3_slotine_single_zero.yaml
"""
import argparse
import csv
import glob
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def temps(folder):
    return sorted(glob.glob(os.path.join(folder, "*.racsim-tmp.*")))


def listing(folder):
    return sorted(os.listdir(folder))


def mount_tmpfs(folder, opts):
    if os.geteuid() != 0:
        return False
    p = subprocess.run(["mount", "-t", "tmpfs", "-o", opts, "tmpfs", folder], capture_output=True)
    return p.returncode == 0


def umount(folder):
    subprocess.run(["umount", folder], capture_output=True)


def run(racsim, args, env=None, cwd=None):
    e = dict(os.environ, LC_ALL="C")
    if env:
        e.update(env)
    return subprocess.run([racsim] + args, capture_output=True, text=True, env=e, cwd=cwd)


def the_commands(S, F):
    """The output commands of racsim, each writing into folder F."""
    return {
        "run": ["run", S, "-q", "-o", f"{F}/x.h5"],
        "sweep": ["sweep", S, "-q", "--set", "duration=0.5", "--grid", "controller.adaptation.P=1,2", "-o", f"{F}/sw.h5"],
        "bound": ["bound", S, "-q", "--set", "duration=0.2", "--param", "controller.adaptation.P", "--lo", "1",
                  "--hi", "100", "--log", "--rtol", "0.5", "-o", f"{F}/b.csv"],
    }


skipped = []


def preload_works(racsim):
    """LD_PRELOAD reaches only a dynamically linked racsim (RACSIM_STATIC links it -static)."""
    p = subprocess.run(["ldd", racsim], capture_output=True, text=True)
    return p.returncode == 0 and "not a dynamic executable" not in p.stdout + p.stderr


def disk_full(racsim, preload, S, work):
    F = os.path.join(work, "full")
    os.makedirs(F)
    mounted = mount_tmpfs(F, "size=256k")
    if not mounted and not preload_works(racsim):
        skipped.append("disk full: no tmpfs can be mounted here and LD_PRELOAD cannot reach a static racsim")
        return
    how = "a 256 KiB tmpfs" if mounted else "LD_PRELOAD write budget"
    # The room each command finds: the run's file does not fit in 24 KiB; the sweep's journal
    # fits in 8 KiB but its summary does not; the bound's CSV finds none.
    room = {"run": 24 * 1024, "sweep": 8 * 1024, "bound": 0}
    env = None
    try:
        for name, args in the_commands(S, F).items():
            if mounted:
                for f in listing(F):
                    os.remove(os.path.join(F, f))
                with open(os.path.join(F, "filler"), "wb") as f:
                    try:
                        f.write(b"\0" * (256 * 1024 - room[name]))
                    except OSError:
                        pass
            else:
                env = {"LD_PRELOAD": preload, "RACSIM_FAULT_WRITE_BYTES": str(room[name])}
            before = listing(F)
            p = run(racsim, args, env)
            check(p.returncode == 4, f"disk full ({how}): {name} exits 4 (got {p.returncode})")
            check("No space left on device" in p.stderr, f"disk full: {name} says why: {p.stderr.strip()[:160]}")
            left = [f for f in listing(F) if f not in before]
            if name == "sweep":
                journal = [f for f in left if f.endswith(".journal.csv")]
                rows = sum(1 for _ in open(os.path.join(F, journal[0]))) - 1 if journal else 0
                check(bool(journal) and rows > 0 and "--resume" in p.stderr,
                      f"disk full: sweep keeps its journal of finished runs and says so ({rows} rows)")
                left = [f for f in left if f not in journal]
            check(left == [], f"disk full: {name} leaves nothing behind ({left})")
    finally:
        if mounted:
            umount(F)


def read_only(racsim, preload, S, work):
    R = os.path.join(work, "ro")
    os.makedirs(R)
    env = None
    if mount_tmpfs(R, "ro,size=64k"):
        how, reason, mounted = "a read-only tmpfs", "Read-only file system", True
    elif os.geteuid() == 0:
        if not preload_works(racsim):  # root ignores a mode-555 folder; the preload cannot reach -static
            skipped.append("read-only: no tmpfs can be mounted here, root ignores file modes, and LD_PRELOAD "
                           "cannot reach a static racsim")
            return
        how, reason, mounted = "LD_PRELOAD EROFS", "Read-only file system", False
        env = {"LD_PRELOAD": preload, "RACSIM_FAULT_READONLY_DIR": R}
    else:
        os.chmod(R, 0o555)
        how, reason, mounted = "a mode-555 folder", "Permission denied", False
    try:
        cmds = the_commands(S, R)
        shard = os.path.join(work, "shard.h5")
        p = run(racsim, ["sweep", S, "-q", "--set", "duration=0.2", "--grid", "controller.adaptation.P=1,2", "-o", shard])
        check(p.returncode == 0, "read-only: a shard to merge is written elsewhere")
        cmds["merge"] = ["merge", shard, "-o", f"{R}/m.h5"]
        # The summary elsewhere, the runs' files into the read-only folder: refused up front (issue 20:
        # it ran every point and exited 5).
        kept = os.path.join(work, "kept.h5")
        cmds["sweep --keep-runs"] = ["sweep", S, "-q", "--set", "duration=0.2", "--grid", "controller.adaptation.P=1,2",
                                     "--keep-runs", R, "-o", kept]
        for name, args in cmds.items():
            p = run(racsim, args, env)
            check(p.returncode == 4, f"read-only ({how}): {name} exits 4 (got {p.returncode})")
            check(reason in p.stderr, f"read-only: {name} says why: {p.stderr.strip()[:160]}")
            check("completed" not in p.stdout and "critical" not in p.stdout,
                  f"read-only: {name} refuses before any work")
            check(listing(R) == [], f"read-only: {name} leaves nothing ({listing(R)})")
            check(not os.path.exists(kept) and not os.path.exists(kept + ".journal.csv"),
                  f"read-only: {name} writes no summary or journal elsewhere")
    finally:
        if mounted:
            umount(R)
        else:
            os.chmod(R, 0o755)


def kill_runs(racsim, S, work, tries, rng):
    K = os.path.join(work, "kill_run")
    os.makedirs(K)
    killed, left_output = 0, False
    for i in range(tries):
        # 2000 s: about 2 s of work, well past the latest kill at 0.5 s (a 200-s run now ends in 0.2 s)
        p = subprocess.Popen([racsim, "run", S, "-q", "--set", "duration=2000", "-o", f"{K}/x.h5"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(rng.uniform(0.0, 0.5))
        was_killed = p.poll() is None
        if was_killed:
            p.send_signal(signal.SIGKILL)
            killed += 1
        p.wait()
        if was_killed:
            left_output = left_output or os.path.exists(f"{K}/x.h5")
        elif p.returncode == 0:  # it finished before the kill: a whole file, removed for the next try
            os.remove(f"{K}/x.h5")
    stale = temps(K)
    print(f"     {killed} of {tries} runs killed; {len(stale)} temporary files left by them")
    check(killed > tries // 2, f"SIGKILL: most runs were killed midway ({killed} of {tries})")
    check(not left_output, "SIGKILL: no killed run left an output file")
    p = run(racsim, ["run", S, "-q", "--set", "duration=0.1", "-o", f"{K}/after.h5"])
    check(p.returncode == 0 and temps(K) == [], f"SIGKILL: the next run in the folder removed the stale temporary "
                                                f"files ({len(temps(K))} left)")


def interrupt_sweep(racsim, S, work):
    """Ctrl-C (SIGINT to the process group) of a sweep writing --keep-runs: no temporary file."""
    K = os.path.join(work, "interrupt")
    os.makedirs(K)
    p = subprocess.Popen([racsim, "sweep", S, "-q", "--set", "duration=2000", "--grid", "controller.adaptation.P=1,2,3,4",
                          "--keep-runs", f"{K}/runs", "-o", f"{K}/sw.h5"], start_new_session=True,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(0.5)
    os.killpg(p.pid, signal.SIGINT)
    p.wait()
    time.sleep(0.3)
    check(temps(f"{K}/runs") == [] and temps(K) == [], f"SIGINT: an interrupted sweep leaves no temporary file "
                                                      f"({temps(f'{K}/runs') + temps(K)})")


def live_in_group(pgid):
    """The processes of group pgid that are not zombies (a reaped-late zombie runs nothing)."""
    live = []
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            text = open(f"/proc/{d}/stat").read()
        except OSError:
            continue
        fields = text[text.rfind(")") + 2:].split()
        if int(fields[2]) == pgid and fields[0] not in "ZX":
            live.append(int(d))
    return live


def orphaned_workers(racsim, S, work):
    """SIGKILL of a sweep's parent alone, SIGTERM of a tune: the workers die with it (issue 20: they
    ran 0.5 to 2.5 s more and wrote files), and leave no temporary file."""
    K = os.path.join(work, "orphans")
    os.makedirs(K)
    long_runs = ["--set", "duration=2000", "--set", "expect={}"]
    jobs = {
        "sweep (SIGKILL of the parent)": ([racsim, "sweep", S, "-q", *long_runs, "--grid", "controller.adaptation.P=1,2",
                                           "-j", "2", "--keep-runs", f"{K}/runs", "-o", f"{K}/sw.h5"], signal.SIGKILL),
        "tune (SIGTERM)": ([racsim, "tune", S, "-q", *long_runs, "--param", "controller.adaptation.P=log(1,40)",
                            "--popsize", "2", "--max-evals", "2", "-j", "2", "-o", f"{K}/t.h5"], signal.SIGTERM),
    }
    for name, (cmd, sig) in jobs.items():
        p = subprocess.Popen(cmd, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.monotonic() + 10
        while len(live_in_group(p.pid)) < 3 and time.monotonic() < deadline:  # the parent and its 2 workers
            time.sleep(0.05)
        check(len(live_in_group(p.pid)) >= 3, f"orphans: {name} started its workers")
        p.send_signal(sig)  # the parent alone, not the group
        p.wait()
        t0 = time.monotonic()
        while live_in_group(p.pid) and time.monotonic() - t0 < 2:
            time.sleep(0.02)
        left = live_in_group(p.pid)
        check(left == [], f"orphans: {name}: the workers end with their parent ({len(left)} still running "
                          f"after {time.monotonic() - t0:.2f} s)")
        for pid in left:
            os.kill(pid, signal.SIGKILL)
        time.sleep(0.1)
        check(temps(K) == [] and (not os.path.isdir(f"{K}/runs") or temps(f"{K}/runs") == []),
              f"orphans: {name}: no temporary file of a worker is left")


def table(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    drop = rows[0].index("wall_time")
    return [[v for k, v in enumerate(r) if k != drop] for r in rows]


def kill_sweeps(racsim, S, work, tries, rng):
    K = os.path.join(work, "kill_sweep")
    os.makedirs(K)
    args = ["sweep", S, "-q", "--set", "duration=1", "--grid", "controller.adaptation.P=lin(1,40,8)", "--grid",
            "controller.lambda=10,20"]
    p = run(racsim, args + ["-o", f"{K}/ref.h5"])
    check(p.returncode == 0, "SIGKILL: the uninterrupted sweep")
    ref = table(f"{K}/ref.csv")
    for i in range(tries):
        out = f"{K}/sw{i}.h5"
        keep = f"{K}/runs{i}"
        cmd = [racsim] + args + ["-o", out, "--keep-runs", keep]
        p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(rng.uniform(0.05, 1.0))
        if p.poll() is None:
            p.send_signal(signal.SIGKILL)
        p.wait()
        time.sleep(0.2)  # the orphaned workers see their parent gone and exit
        r = run(racsim, args + ["-o", out, "--keep-runs", keep, "--resume"])
        check(r.returncode == 0, f"SIGKILL sweep {i}: --resume completes ({r.stderr.strip()[:120]})")
        same = os.path.exists(out.replace(".h5", ".csv")) and table(out.replace(".h5", ".csv")) == ref
        check(same, f"SIGKILL sweep {i}: the resumed summary equals the uninterrupted one")
        check(temps(K) == [] and temps(keep) == [], f"SIGKILL sweep {i}: no temporary file left "
                                                    f"({temps(K) + temps(keep)})")
        check(not os.path.exists(out + ".journal.csv"), f"SIGKILL sweep {i}: the journal is gone")
        check(len(glob.glob(os.path.join(keep, "run_*.h5"))) == 16, f"SIGKILL sweep {i}: every run's file is kept")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--racsim", required=True)
    ap.add_argument("--preload", required=True)
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--run-kills", type=int, default=20)
    ap.add_argument("--sweep-kills", type=int, default=4)
    ap.add_argument("--seed", type=int, default=20261215)
    a = ap.parse_args()
    racsim, S = os.path.abspath(a.racsim), os.path.abspath(a.scenario)
    rng = random.Random(a.seed)
    work = tempfile.mkdtemp(prefix="racsim-faults-")
    try:
        disk_full(racsim, os.path.abspath(a.preload), S, work)
        read_only(racsim, os.path.abspath(a.preload), S, work)
        kill_runs(racsim, S, work, a.run_kills, rng)
        interrupt_sweep(racsim, S, work)
        orphaned_workers(racsim, S, work)
        kill_sweeps(racsim, S, work, a.sweep_kills, rng)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    for why in skipped:
        print("SKIP " + why)
    print(f"{len(failures)} failure(s), {len(skipped)} part(s) skipped")
    if failures:
        return 1
    return 77 if skipped else 0  # ctest: SKIP_RETURN_CODE 77, shown as skipped, not passed


if __name__ == "__main__":
    sys.exit(main())
