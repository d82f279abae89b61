#!/usr/bin/python3
"""Writes tests/hostile/cases2.jsonl, the second hostile corpus (issue 20, docs/reliability.md).

The 59 cases an independent attack found not clean, one case each (some with a companion that
must pass, so that a limit is not mistaken for a fix): the URDF reader (stack depth, quadratic
walks, values the DH table refuses, text that is not one <robot>, numbers that are not decimal,
overflowing derived quantities), forged HDF5 shards given to `merge` and `sweep --resume`, and
the command line (empty values, NaN, duplicated keys, strict --shard, extra arguments, limits
checked before expansion). Same format as make_corpus.py's, run by run_corpus.py, with two more
kinds of file: "@forge:NAME" (a real shard of a short sweep, then edited with h5py) and
"@gen:NAME" (a generated URDF), and "within" (seconds the case must end in).

    /usr/bin/python3 tests/hostile/make_corpus2.py [OUT]  # regenerate (deterministic)
"""
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BASE = open(os.path.join(ROOT, "scenarios/thesis/ch3_slotine_single_zero.yaml"), encoding="utf-8").read()
DH = open(os.path.join(ROOT, "scenarios/serial/puma560_slotine_li.yaml"), encoding="utf-8").read()
ERR = r"^racsim: error: "
cases = []


def add(name, files, args, exit_code, says, at=None, within=None):
    enc = {}
    for k, v in files.items():
        enc[k] = {"text": v} if isinstance(v, str) else {"text": json.dumps(v)}
    case = {"id": f"{len(cases) + 1:03d}-{name}", "files": enc, "args": args, "exit": exit_code, "says": says, "at": at}
    if within:
        case["within"] = within
    cases.append(case)


# ---- URDF ------------------------------------------------------------------------------------
U = "plant: {type: serial, urdf: arm.urdf}\ncontroller: {scheme: pd, feedback: {K1: 100}}\n"
INERTIAL = '<inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" iyz="0" ixz="0"/></inertial>'


DEFAULT_LIMIT = '<limit lower="-1" upper="1" effort="10" velocity="1"/>'


def arm(joint_extra=DEFAULT_LIMIT, link_extra="", after="", mass="1", origin=""):
    """A one-joint arm: base, a revolute joint, link1."""
    return ('<?xml version="1.0"?>\n<robot name="r">\n  <link name="base"/>\n'
            '  <joint name="j1" type="revolute">\n    <parent link="base"/>\n    <child link="link1"/>\n'
            '    <axis xyz="0 0 1"/>\n    ' + joint_extra + '\n'
            '  </joint>\n  <link name="link1">\n    <inertial>' + origin + '<mass value="' + mass + '"/>'
            '<inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" iyz="0" ixz="0"/></inertial>\n  </link>\n' + link_extra +
            '</robot>\n' + after)


def urdf(name, text, says, exit_code=2, at=r"^racsim: error: u\.yaml:\d+:\d+: plant\.urdf: .*arm\.urdf:\d+:\d+: ", within=None):
    add("urdf-" + name, {"u.yaml": U, "arm.urdf": text}, ["check", "u.yaml"], exit_code, says, at, within)


def gen(name, spec, says, exit_code=2, at=ERR, within=None):
    add("urdf-" + name, {"u.yaml": U, "@gen:arm.urdf": spec}, ["check", "u.yaml"], exit_code, says, at, within)


gen("fixed-after-30000", {"gen": "fixed_after", "n": 30000}, "more than 10000 links (the limit)", within=10)
gen("fixed-after-9000-ok", {"gen": "fixed_after", "n": 9000}, "", exit_code=0, at=None, within=20)
gen("fixed-before-30000", {"gen": "fixed_before", "n": 30000}, "more than 10000 links (the limit)", within=10)
gen("fixed-before-9000-ok", {"gen": "fixed_before", "n": 9000}, "", exit_code=0, at=None, within=20)
gen("nested-30000", {"gen": "nested", "n": 30000}, "XML nested more than 64 levels deep", within=10)
gen("elements-200001", {"gen": "elements", "n": 200001}, "more than 200000 XML elements", within=10)
lim = '<limit lower="{}" upper="{}" effort="{}" velocity="{}"/>'
urdf("limit-lower-above-upper", arm(lim.format(1, -1, 10, 1)), "expected lower <= upper")
urdf("limit-negative-effort", arm(lim.format(-1, 1, -10, 1)), "<limit effort=\"-10\">: expected a number >= 0")
urdf("limit-negative-velocity", arm(lim.format(-1, 1, 10, -1)), "<limit velocity=\"-1\">: expected a number >= 0")
urdf("dynamics-negative-damping", arm(lim.format(-1, 1, 10, 1) + '<dynamics damping="-0.5"/>'),
     "<dynamics damping=\"-0.5\">: expected a number >= 0")
urdf("dynamics-negative-friction", arm(lim.format(-1, 1, 10, 1) + '<dynamics friction="-2"/>'),
     "<dynamics friction=\"-2\">: expected a number >= 0")
urdf("axis-zero", arm().replace('<axis xyz="0 0 1"/>', '<axis xyz="0 0 0"/>'), "found the zero vector")
urdf("axis-huge-ok", arm().replace('<axis xyz="0 0 1"/>', '<axis xyz="1e200 1e200 0"/>'), "", exit_code=0, at=None)
urdf("axis-tiny-ok", arm().replace('<axis xyz="0 0 1"/>', '<axis xyz="1e-200 1e-200 0"/>'), "", exit_code=0, at=None)
urdf("second-robot", arm(after='<robot name="s"><link name="x"/></robot>\n'), "a second top-level element <robot>")
urdf("text-after-robot", arm(after="trailing words\n"), "text after </robot>")
urdf("control-byte-after-robot", arm(after="\x01\n"), "a control character (0x01)")
# Found by urdf_fuzz (a leak: the links' shared pointers held each other).
urdf("detached-loop", arm(link_extra='  <link name="p">' + INERTIAL + '</link>\n  <link name="q">' + INERTIAL + '</link>\n'
                          '  <joint name="jp" type="fixed"><parent link="p"/><child link="q"/></joint>\n'
                          '  <joint name="jq" type="fixed"><parent link="q"/><child link="p"/></joint>\n'),
     "not a chain: its joints form a loop")
urdf("hex-mass", arm(mass="0x10"), "<mass value=\"0x10\">: expected a finite decimal number")
urdf("inf-word-mass", arm(mass="infinity"), "expected a finite decimal number")
urdf("overflowing-inertia", arm(mass="1e300", origin='<origin xyz="1e10 0 0"/>'), "not finite in double precision")
add("dh-overflow", {"s.yaml": DH.replace("[0.672,   0,      1.5707963267948966]", "[1e308,   1e308,      1.5707963267948966]")},
    ["check", "s.yaml"], 2, "not finite in double precision", r"^racsim: error: s\.yaml:\d+:\d+: plant\.dh: ")
add("dh-name-clash", {"s.yaml": DH.replace("- {m: 0,    r: [0, 0, 0],", "- {name: link2, m: 0,    r: [0, 0, 0],")},
    ["check", "s.yaml"], 2, "is named 'link2' as link 1 is", r"^racsim: error: s\.yaml:\d+:\d+: plant\.links\.0\.name: ")

# ---- forged shards: merge and sweep --resume ---------------------------------------------------
S = {"s.yaml": BASE}


def shards(muts):
    return {"s.yaml": BASE, "@forge:a.h5": {"shard": "1/2", "muts": muts}, "@forge:b.h5": {"shard": "2/2", "muts": []}}


def merge(name, muts, says, at=r"^racsim: error: a\.h5: "):
    add("merge-" + name, shards(muts), ["merge", "a.h5", "b.h5", "-o", "m.h5"], 2, says, at)


merge("rows-array", [["attr", "/", "rows", [2, 2, 2], "u8"]], "attribute rows of /: expected a scalar integer")
merge("total-runs-array", [["attr", "/", "total_runs", [4, 4], "u8"]], "attribute total_runs of /: expected a scalar integer")
merge("seeds-array", [["attr", "/", "seeds", [1, 1], "u8"]], "attribute seeds of /: expected a scalar integer")
merge("units-64-strings", [["attr", "/runs/max_abs_e", "units", ["rad"] * 64, "str"]],
      "attribute units of /runs/max_abs_e: expected a scalar string")
merge("joints-9", [["attr", "/", "joints", 9, "u8"], ["widen", 9]], "attribute joints of /: expected an integer from 1 to 8, found 9")
merge("joints-64", [["attr", "/", "joints", 64, "u8"], ["widen", 64]], "expected an integer from 1 to 8, found 64")
merge("joints-2p32-plus-2", [["attr", "/", "joints", 2 ** 32 + 2, "u8"]], "expected an integer from 1 to 8, found 4294967298")
merge("kind-string-array", [["attr", "/", "kind", ["racsim sweep", "x"], "str"]], "attribute kind of /: expected a scalar string")
merge("total-runs-2p40", [["attr", "/", "total_runs", 2 ** 40, "u8"]], "expected an integer from 0 to 1000000, found 1099511627776")
merge("paths-absolute", [["attr", "/", "paths", ["/runs/seed"], "str"]], "entry 0 \"/runs/seed\" is not a scenario key path")
merge("rows-beyond-total-zero", [["attr", "/", "total_runs", 0, "u8"]], "attribute rows of /: expected an integer from 0 to 0, found 2")
merge("seed-strings", [["dset", "/runs/seed", ["a", "b"], "str"]], "/runs/seed: expected integers of shape (2), found a string dataset")
merge("status-unknown", [["dset", "/runs/status", ["completed", "exploded"], "str"]], "/runs/status: row 1: expected completed")
merge("run-twice", [["dset", "/runs/run", [0, 0], "u8"]], "/runs/run: run 0 appears twice")
merge("run-beyond-total", [["dset", "/runs/run", [0, 9], "u8"]], "/runs/run: row 1 is run 9, beyond total_runs 4")
merge("metric-wrong-shape", [["dset", "/runs/max_abs_e", [1.0, 2.0], "f8"]], "/runs/max_abs_e: expected numbers of shape (2, 2)")
merge("seeds-not-dividing", [["attr", "/", "seeds", 3, "u8"]], "3 members per point do not divide total_runs 4")
merge("runs-missing", [["del", "/runs"]], "/runs: missing")
merge("rows-signed-negative", [["attr", "/", "rows", -1, "i8"]], "attribute rows of /: expected an integer from 0 to 4, found -1")
merge("value-path-missing", [["attr", "/", "paths", ["controller.lambda"], "str"]], "/runs/values/controller.lambda: missing")
add("merge-fifo", {"s.yaml": BASE, "@fifo:a.h5": ""}, ["merge", "a.h5", "-o", "m.h5"], 2, "not a regular file",
    r"^racsim: error: a\.h5: ")
add("resume-kind-string-array", {"s.yaml": BASE, "@forge:a.h5": {"shard": "1/1", "muts": [["attr", "/", "kind", ["racsim sweep", "x"], "str"]]}},
    ["sweep", "s.yaml", "--set", "duration=0.01", "--grid", "controller.adaptation.P=1,2,3,4", "--resume", "-q", "-o", "a.h5"], 2,
    "attribute kind of /: expected a scalar string", r"^racsim: error: /\S*/a\.h5: ")
add("resume-joints-9", {"s.yaml": BASE, "@forge:a.h5": {"shard": "1/1", "muts": [["attr", "/", "joints", 9, "u8"]]}},
    ["sweep", "s.yaml", "--set", "duration=0.01", "--grid", "controller.adaptation.P=1,2,3,4", "--resume", "-q", "-o", "a.h5"], 2,
    "expected an integer from 1 to 8, found 9", r"^racsim: error: /\S*/a\.h5: ")

# ---- the command line ----------------------------------------------------------------------------
B = ["bound", "s.yaml", "--param", "controller.adaptation.P", "--lo", "1", "--hi", "2"]
G = ["--grid", "controller.adaptation.P=1,2"]
T = ["tune", "s.yaml", "--param", "controller.adaptation.P=log(1,40)", "-o", "t.h5"]
cli = [
    ("run-o-empty", ["run", "s.yaml", "-o", ""], "-o: an empty value", r"^racsim: error: -o: "),
    ("run-seeds-empty", ["run", "s.yaml", "--seeds", ""], "--seeds: an empty value", r"^racsim: error: --seeds: "),
    ("run-seed-empty", ["run", "s.yaml", "--seed", ""], "--seed: an empty value", r"^racsim: error: --seed: "),
    ("bound-o-empty", B + ["-o", ""], "-o: an empty value", r"^racsim: error: -o: "),
    ("ablate-o-empty", ["ablate", "s.yaml", "-o", ""], "-o: an empty value", r"^racsim: error: -o: "),
    ("tune-write-scenario-empty", T + ["--write-scenario", ""], "--write-scenario: an empty value",
     r"^racsim: error: --write-scenario: "),
    ("sweep-keep-runs-empty", ["sweep", "s.yaml"] + G + ["--keep-runs", "", "-o", "w.h5"], "--keep-runs: an empty value",
     r"^racsim: error: --keep-runs: "),
    ("bound-drift-max-nan", B + ["--drift-max", "nan"], "--drift-max nan: expected a finite number", r"^racsim: error: --drift-max "),
    ("bound-saturated-max-nan", B + ["--saturated-max", "nan"], "--saturated-max nan: expected a finite number",
     r"^racsim: error: --saturated-max "),
    ("bound-rtol-inf", B + ["--rtol", "inf"], "--rtol inf: expected a finite number", r"^racsim: error: --rtol "),
    ("bound-rtol-tiny", B + ["--rtol", "1e-300"], "expected at least 1e-12", r"^racsim: error: --rtol "),
    ("bound-param-twice", B + ["--param", "controller.adaptation.P"], "given twice", r"^racsim: error: --param "),
    ("tune-param-twice", T + ["--param", "controller.adaptation.P=lin(1,2)"], "given twice", r"^racsim: error: --param "),
    ("shard-three-parts", ["sweep", "s.yaml"] + G + ["--shard", "1/2/3", "-o", "w.h5"], "expected i/N", r"^racsim: error: --shard "),
    ("shard-trailing-slash", ["sweep", "s.yaml"] + G + ["--shard", "1/2/", "-o", "w.h5"], "expected i/N", r"^racsim: error: --shard "),
    ("shard-2-3-1", ["sweep", "s.yaml"] + G + ["--shard", "2/3/1", "-o", "w.h5"], "expected i/N", r"^racsim: error: --shard "),
    ("version-extra", ["--version", "extra"], "takes no argument", r"^racsim: error: --version extra"),
    ("help-extra", ["--help", "extra"], "takes no argument", r"^racsim: error: --help extra"),
    ("tune-popsize-seeds-huge", T + ["--popsize", "1000000", "--seeds", "100000"], "more than the limit of 1000000 (raise it with --max-runs N)",
     r"^racsim: error: tune: "),
    ("tune-popsize-2e9", T + ["--popsize", "2000000000"], "more than the limit of 1000000", r"^racsim: error: tune: "),
    ("grid-two-axes-of-1e6", ["sweep", "s.yaml", "--grid", "controller.adaptation.P=lin(1,40,1000000)", "--grid",
                              "controller.lambda=lin(1,40,1000000)", "-o", "w.h5"], "1e+12 runs, more than the limit of 1000000",
     r"^racsim: error: sweep: the grid"),
    ("dry-run-of-1e6-points", ["sweep", "s.yaml", "--grid", "controller.adaptation.P=lin(1,40,1000)", "--grid",
                               "controller.lambda=lin(1,40,1000)", "--dry-run", "-o", "w.h5"],
     "1e+06 points to check, more than the limit of 100000 (raise it with --max-checks N", r"^racsim: error: --dry-run: "),
    ("bound-max-bisections-zero", B + ["--max-bisections", "0"], "expected 1 to 10000", r"^racsim: error: --max-bisections "),
    ("timeout-inf", ["sweep", "s.yaml"] + G + ["--timeout", "inf", "-o", "w.h5"], "--timeout inf: expected seconds >= 0",
     r"^racsim: error: --timeout "),
]
for name, args, says, at in cli:
    add("cli-" + name, dict(S), args, 2, says, at, within=2 if "1e6" in name or "popsize" in name else None)

# Right as they are (docs/reliability.md): `-o -` is standard output for a text output, and a
# command without a scenario runs the embedded default, as `run` does.
add("ablate-o-dash-is-stdout", dict(S), ["ablate", "s.yaml", "--set", "duration=0.05", "--repeats", "0", "-q", "-o", "-"], 0, "")
add("sweep-without-scenario-dry-run", {}, ["sweep", "--grid", "duration=0.1,0.2", "--dry-run", "-o", "w.h5"], 0, "")

out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "cases2.jsonl")
with open(out, "w", encoding="utf-8") as f:
    for c in cases:
        f.write(json.dumps(c, ensure_ascii=False) + "\n")
print(f"{len(cases)} cases -> {out}")
