#!/usr/bin/python3
"""Runs the hostile-input corpus (cases.jsonl, written by make_corpus.py) against racsim.

For every case, in a fresh empty folder: writes the case's files, runs racsim with the
case's arguments, and checks
  - the exit status is the one stated (a signal, i.e. a crash, always fails);
  - standard error holds the stated fragment, and its first line matches the stated
    location pattern (file:line:column, the flag, or the file);
  - nothing was written: the folder holds exactly what it held before, byte for byte,
    and /dev/null is still a character device;
  - it ended within the hang limit (a hang is a failure, not a benchmark), and within the
    case's own "within" seconds when it states one (a limit checked before the work).

    /usr/bin/python3 tests/hostile/run_corpus.py --racsim build/racsim [--shard 1/2] [-k NAME]
"""
import argparse
import base64
import concurrent.futures
import hashlib
import json
import os
import re
import stat
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
HANG_LIMIT = 60  # s


def snapshot(folder):
    state = {}
    for root, dirs, files in os.walk(folder):
        for name in dirs + files:
            p = os.path.join(root, name)
            st = os.lstat(p)
            digest = None
            if stat.S_ISREG(st.st_mode):
                with open(p, "rb") as f:
                    digest = hashlib.sha256(f.read()).hexdigest()
            elif stat.S_ISLNK(st.st_mode):
                digest = os.readlink(p)
            state[os.path.relpath(p, folder)] = (stat.S_IFMT(st.st_mode), digest)
    return state


def forge(path, muts):
    """Edits the shard `path` with h5py: ["attr", object, name, value, dtype] (dtype "str": strings),
    ["dset", path, values, dtype], ["del", path], ["widen", n] (every 2-D dataset of /runs n wide)."""
    import h5py  # only the forged cases need it
    import numpy as np
    with h5py.File(path, "r+") as f:
        for m in muts:
            if m[0] == "attr":
                _, obj, name, value, dtype = m
                if name in f[obj].attrs:
                    del f[obj].attrs[name]
                if dtype == "str":
                    f[obj].attrs[name] = value if isinstance(value, str) else np.array(value, dtype=h5py.string_dtype())
                else:
                    f[obj].attrs.create(name, np.array(value, dtype=dtype))
            elif m[0] == "dset":
                _, p, value, dtype = m
                if p in f:
                    del f[p]
                f.create_dataset(p, data=np.array(value, dtype=h5py.string_dtype() if dtype == "str" else dtype))
            elif m[0] == "del":
                del f[m[1]]
            elif m[0] == "widen":
                for k in [k for k in f["runs"] if isinstance(f["runs"][k], h5py.Dataset) and f["runs"][k].ndim == 2]:
                    rows = f["runs"][k].shape[0]
                    del f["runs"][k]
                    f["runs"].create_dataset(k, data=np.zeros((rows, m[1])))


def generated(spec):
    """A URDF of many links or deep nesting, generated (unique names do not fit "parts")."""
    n, kind = spec["n"], spec["gen"]
    inertial = ('<inertial><mass value="0.1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" iyz="0" ixz="0"/>'
                '</inertial>')
    joint = ('<joint name="{0}" type="{1}"><parent link="{2}"/><child link="{3}"/><origin xyz="0 0 0.001"/>'
             '<axis xyz="0 0 1"/>{4}</joint>\n')
    limit = '<limit lower="-1" upper="1" effort="10" velocity="1"/>'
    out = ['<?xml version="1.0"?>\n<robot name="g">\n<link name="base"/>\n']
    if kind == "fixed_after":  # one revolute joint, then n fixed links hanging from its link
        out.append(joint.format("j", "revolute", "base", "l0", limit) + '<link name="l0">' + inertial + '</link>\n')
        for k in range(1, n + 1):
            out.append(joint.format("f%d" % k, "fixed", "l%d" % (k - 1), "l%d" % k, "") +
                       '<link name="l%d">%s</link>\n' % (k, inertial))
    elif kind == "fixed_before":  # n fixed links, then the only joint
        for k in range(1, n + 1):
            out.append(joint.format("f%d" % k, "fixed", "base" if k == 1 else "l%d" % (k - 1), "l%d" % k, "") +
                       '<link name="l%d"/>\n' % k)
        out.append(joint.format("j", "revolute", "l%d" % n, "tip", limit) + '<link name="tip">' + inertial + '</link>\n')
    elif kind == "nested":
        out.append("<a>" * n + "</a>" * n + "\n")
    elif kind == "elements":
        out.append("<x/>" * n + "\n")
    out.append("</robot>\n")
    return "".join(out)


def materialize(case, folder, racsim):
    for name, spec in case["files"].items():
        if name.startswith("@link:"):
            os.symlink(spec["text"], os.path.join(folder, name[6:]))
        elif name.startswith("@fifo:"):  # a named pipe nobody writes to
            os.mkfifo(os.path.join(folder, name[6:]))
        elif name.startswith("@forge:"):  # a shard of a short sweep of s.yaml, then edited
            spec = json.loads(spec["text"])
            subprocess.run([racsim, "sweep", "s.yaml", "--set", "duration=0.01", "--grid", "controller.adaptation.P=1,2,3,4",
                            "--shard", spec["shard"], "-q", "-o", name[7:]], cwd=folder, check=True, capture_output=True)
            forge(os.path.join(folder, name[7:]), spec["muts"])
        elif name.startswith("@gen:"):
            with open(os.path.join(folder, name[5:]), "w", encoding="utf-8") as f:
                f.write(generated(json.loads(spec["text"])))
        elif name.startswith("@run:"):  # the file of one short racsim run of the named scenario
            subprocess.run([racsim, "run", spec["text"], "--set", "duration=0.01", "-q", "-o", name[5:]], cwd=folder,
                           check=True, capture_output=True)
        else:
            if "b64" in spec:
                data = base64.b64decode(spec["b64"])
            elif "parts" in spec:
                data = "".join(t * n for t, n in spec["parts"]).encode("utf-8")
            else:
                data = spec["text"].encode("utf-8")
            with open(os.path.join(folder, name), "wb") as f:
                f.write(data)


def run_case(case, racsim):
    with tempfile.TemporaryDirectory(prefix="racsim-hostile-") as folder:
        materialize(case, folder, racsim)
        before = snapshot(folder)
        t0 = time.monotonic()
        try:
            p = subprocess.run([racsim] + case["args"], cwd=folder, capture_output=True, timeout=HANG_LIMIT,
                               env=dict(os.environ, LC_ALL="C"))
        except subprocess.TimeoutExpired:
            return f"hung: no exit within {HANG_LIMIT} s", HANG_LIMIT
        took = time.monotonic() - t0
        err = p.stderr.decode("utf-8", "replace")
        problems = []
        if case.get("within") and took > case["within"]:
            problems.append(f"took {took:.1f} s, more than the {case['within']} s it must end in")
        if p.returncode < 0:
            problems.append(f"killed by signal {-p.returncode} (a crash)")
        elif p.returncode != case["exit"]:
            problems.append(f"exit {p.returncode}, expected {case['exit']}")
        if case["says"] and case["says"] not in err:
            problems.append(f"stderr lacks {case['says']!r}")
        if case.get("at") and not re.search(case["at"], err.splitlines()[0] if err else ""):
            problems.append(f"first line does not match {case['at']!r}")
        after = snapshot(folder)
        if after != before:
            added = sorted(set(after) - set(before))
            changed = sorted(k for k in before if k in after and after[k] != before[k])
            problems.append(f"the folder changed: new {added}, changed {changed}")
        if not stat.S_ISCHR(os.stat("/dev/null").st_mode):
            problems.append("/dev/null is no longer a character device")
        if problems:
            return "; ".join(problems) + "\n      stderr: " + err.strip()[:400], took
        return None, took


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--racsim", required=True)
    ap.add_argument("--cases", default=os.path.join(HERE, "cases.jsonl"))
    ap.add_argument("--shard", default="1/1", help="i/N: the cases with index mod N = i - 1")
    ap.add_argument("-k", default="", help="only the cases whose id contains this")
    ap.add_argument("-j", "--jobs", type=int, default=2)
    a = ap.parse_args()
    racsim = os.path.abspath(a.racsim)
    i, n = (int(x) for x in a.shard.split("/"))
    with open(a.cases, encoding="utf-8") as f:
        cases = [json.loads(line) for line in f if line.strip()]
    mine = [c for k, c in enumerate(cases) if k % n == i - 1 and a.k in c["id"]]
    failed, slowest = [], (0.0, "")
    t0 = time.monotonic()
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for case, (problem, took) in zip(mine, pool.map(lambda c: run_case(c, racsim), mine)):
            slowest = max(slowest, (took, case["id"]))
            if problem:
                failed.append(case["id"])
                print(f"FAIL {case['id']}: {problem}")
    print(f"{len(mine) - len(failed)} of {len(mine)} hostile cases held (shard {a.shard}) in "
          f"{time.monotonic() - t0:.1f} s; slowest {slowest[1]} {slowest[0]:.2f} s")
    return 1 if failed or not mine else 0


if __name__ == "__main__":
    sys.exit(main())
