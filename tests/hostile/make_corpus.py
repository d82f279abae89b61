#!/usr/bin/python3
"""Writes tests/hostile/cases.jsonl, the hostile-input corpus (docs/reliability.md).

Each line is one case: the files it puts in an empty folder, the racsim arguments,
the exit status it expects, a fragment the error must contain ("says") and a regular
expression for where the error is located ("at"). run_corpus.py runs them and checks
that nothing was written. The cases follow the classes of the YAML test suite's error
cases, the issue's reproducers, and mutations of a thesis scenario key by key.

    /usr/bin/python3 tests/hostile/make_corpus.py [OUT]  # regenerate (deterministic)
"""
import base64
import json
import os
import random
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BASE = open(os.path.join(ROOT, "scenarios/thesis/ch3_slotine_single_zero.yaml"), encoding="utf-8").read()
MSD = open(os.path.join(ROOT, "scenarios/thesis/ch2_str_msd.yaml"), encoding="utf-8").read() \
    if os.path.exists(os.path.join(ROOT, "scenarios/thesis/ch2_str_msd.yaml")) else None
FILE_AT = r"^racsim: error: s\.yaml:\d+:\d+: "   # located in the file
FILE_ONLY = r"^racsim: error: s\.yaml: "         # the file as a whole
cases = []


def add(name, files, args, exit_code, says, at=None):
    enc = {}
    for k, v in files.items():
        if isinstance(v, bytes):
            enc[k] = {"b64": base64.b64encode(v).decode()}
        elif isinstance(v, list):  # [(text, times), ...]: large files stay small here
            enc[k] = {"parts": [[t, n] for t, n in v]}
        else:
            enc[k] = {"text": v}
    cases.append({"id": f"{len(cases) + 1:03d}-{name}", "files": enc, "args": args, "exit": exit_code,
                  "says": says, "at": at})


def yaml_case(name, text, says, at=FILE_AT, cmd="check", exit_code=2):
    """text: the file, or [(piece, times), ...]."""
    add(name, {"s.yaml": text}, [cmd, "s.yaml"], exit_code, says, at)


def base_with(old, new, count=1):
    assert old in BASE, old
    return BASE.replace(old, new, count)


# ---- 1. YAML syntax and structure, after the YAML test suite's error classes ------------------
syntax = [
    ("unclosed-flow-seq", "duration: [1, 2\n", "not valid YAML"),
    ("unclosed-flow-map", "plant: {m1: 1\n", "not valid YAML"),
    ("flow-seq-extra-close", "duration: [1]]\n", "not valid YAML"),
    ("flow-map-in-seq-unclosed", "trajectory: [{cos: [}]\n", "not valid YAML"),
    ("bad-indentation", "plant:\n  m1: 1\n m2: 2\n", "not valid YAML"),
    ("tab-indentation", "plant:\n\tm1: 1\n", "not valid YAML"),
    ("seq-map-mix", "events:\n  - {t: 1}\n  param: m2\n", "not valid YAML"),
    ("map-after-seq", "- 1\nkey: 2\n", "a second YAML document starts here"),
    ("key-after-scalar", "duration: 10\n  extra: 1\n", "not valid YAML"),
    ("invalid-escape", 'name: "a\\qb"\n', "not valid YAML"),
    ("unclosed-double-quote", 'name: "abc\n', "a quoted string with no closing \""),
    ("unclosed-single-quote", "name: 'abc\n", "a quoted string with no closing '"),
    ("unclosed-quote-multiline", 'description: "line one\n  line two\nduration: 10\n', "a quoted string with no closing \""),
    ("unclosed-quoted-key", '"name: abc\n', "a quoted string with no closing \""),
    ("undefined-alias", "duration: *nowhere\n", "not valid YAML"),
    ("alias-self-seq", "a: &a [*a]\n", "an alias inside the node its anchor names"),
    ("alias-self-map", "a: &a {b: *a}\n", "an alias inside the node its anchor names"),
    ("alias-self-nested", "a: &a [1, [2, {c: *a}]]\n", "an alias inside the node its anchor names"),
    ("second-document", "name: a\n---\nname: b\n", "a second YAML document"),
    ("second-document-empty", "name: a\n---\n", "a second YAML document"),
    ("document-end-then-more", "name: a\n...\n---\nduration: 5\n", "a second YAML document"),
    ("invalid-tag-LHL4", "--- !invalid{}tag scalar\n", "an explicit tag"),
    ("local-tag", "duration: !foo 10\n", "an explicit tag (!foo)"),
    ("core-tag", "duration: !!str 10\n", "an explicit tag"),
    ("verbatim-tag", "duration: !<tag:yaml.org,2002:int> 10\n", "an explicit tag"),
    ("tag-on-map", "plant: !arm {m1: 1}\n", "an explicit tag"),
    ("yaml-directive-2", "%YAML 2.0\n---\nname: a\n", "not valid YAML"),
    ("block-scalar-bad-indicator", "description: |x\n  text\n", "not valid YAML"),
    ("colon-in-flow-key", "plant: {m1:: 1}\n", "unknown key"),
    ("anchor-at-end", "duration: &\n", "not valid YAML"),
    ("alias-bad-name", "duration: *\n", "not valid YAML"),
    ("complex-key", "? [a, b]\n: 1\n", "expected a key name"),
    ("flow-key-map", "{a: 1}: 2\n", "expected a key name"),
    ("top-level-scalar", "just a string\n", "expected a mapping of scenario keys"),
    ("top-level-sequence", "- duration: 10\n", "expected a mapping of scenario keys"),
    ("top-level-number", "42\n", "expected a mapping of scenario keys"),
    ("empty-file", "", "expected a mapping of scenario keys"),
    ("only-comments", "# nothing here\n# at all\n", "expected a mapping of scenario keys"),
    ("only-document-marker", "---\n", "expected a mapping of scenario keys"),
    ("null-document", "~\n", "expected a mapping of scenario keys"),
    ("duplicate-top-key", "duration: 1\nname: a\nduration: 2\n", "duplicate key (first at line 1"),
    ("duplicate-nested-key", "plant:\n  m1: 1\n  m1: 2\n", "duplicate key"),
    ("duplicate-flow-key", "plant: {m1: 1, m1: 2}\n", "duplicate key"),
    ("duplicate-key-in-list-item", "events:\n  - {t: 1, t: 2, param: m2, scale: 2}\n", "duplicate key"),
    ("merge-key", "a: &a {m1: 1}\nplant:\n  <<: *a\n", "unknown key"),
    ("bom-then-garbage", "\ufeff: : :\n", "expected a key name"),
]
for name, text, says in syntax:
    at = FILE_AT
    if says.startswith("expected a mapping"):
        at = r"^racsim: error: s\.yaml(:\d+:\d+)?: "
    yaml_case(name, text, says, at)

# Nesting and expansion: far beyond any scenario, answered within the limits.
yaml_case("deep-flow-nesting-10k", [("x: ", 1), ("[", 10000), ("]", 10000), ("\n", 1)], "nested more than 64 levels deep")
yaml_case("deep-flow-maps", "x: " + "{a: " * 100 + "1" + "}" * 100 + "\n", "nested more than 64 levels deep")
yaml_case("deep-block-nesting", "".join("  " * i + f"k{i}:\n" for i in range(80)) + "  " * 80 + "v: 1\n",
          "nested more than 64 levels deep")
yaml_case("deep-block-seq", "".join("  " * i + "-\n" for i in range(80)) + "  " * 80 + "- 1\n",
          "nested more than 64 levels deep", at=r"^racsim: error: s\.yaml:\d+:\d+: ")


def laughs(levels, width):
    lines = ["a0: &a0 [" + ",".join(['"lol"'] * width) + "]"]
    for i in range(1, levels):
        lines.append(f"a{i}: &a{i} [" + ",".join([f"*a{i - 1}"] * width) + "]")
    return "\n".join(lines) + "\n"


yaml_case("billion-laughs-9x9", laughs(9, 9), "nodes with the aliases expanded")
yaml_case("billion-laughs-10x10", laughs(10, 10), "nodes with the aliases expanded")
yaml_case("alias-bomb-wide", laughs(3, 100), "nodes with the aliases expanded")
yaml_case("alias-bomb-maps", "a: &a {x: 1, y: 2, z: 3, w: 4}\n" +
          "".join(f"b{i}: &b{i} [{', '.join(['*' + ('a' if i == 0 else f'b{i - 1}')] * 8)}]\n" for i in range(8)),
          "nodes with the aliases expanded")
yaml_case("many-nodes-no-alias", [("x: [", 1), ("1,", 210000), ("1]\n", 1)], "more than 200000 nodes")

# Bytes that are not text.
rng = random.Random(20261215)
add("random-binary-1k", {"s.yaml": bytes(rng.randrange(256) for _ in range(1024))}, ["check", "s.yaml"], 2, "",
    r"^racsim: error: s\.yaml(:\d+:\d+)?: ")
add("random-binary-8k", {"s.yaml": bytes(rng.randrange(256) for _ in range(8192))}, ["check", "s.yaml"], 2, "",
    r"^racsim: error: s\.yaml(:\d+:\d+)?: ")
add("nul-bytes", {"s.yaml": b"name: a\x00b\nduration: 10\n"}, ["check", "s.yaml"], 2, "", r"^racsim: error: s\.yaml")
add("invalid-utf8-value", {"s.yaml": b"name: \xff\xfe\xc3\x28\n"}, ["check", "s.yaml"], 2, "",
    r"^racsim: error: s\.yaml")
add("invalid-utf8-key", {"s.yaml": b"\xc3\x28: 1\n"}, ["check", "s.yaml"], 2, "", r"^racsim: error: s\.yaml")
add("control-characters", {"s.yaml": b"name: a\x07\x1b[31m\nduration: 10\n"}, ["check", "s.yaml"], 2, "",
    r"^racsim: error: s\.yaml")
add("overlong-utf8", {"s.yaml": b"name: \xc0\xaf\n"}, ["check", "s.yaml"], 2, "not UTF-8 text", FILE_AT)
add("utf8-surrogate", {"s.yaml": b"name: \xed\xa0\x80\n"}, ["check", "s.yaml"], 2, "not UTF-8 text", FILE_AT)
add("truncated-utf8", {"s.yaml": b"name: \xe2\x82\n"}, ["check", "s.yaml"], 2, "not UTF-8 text", FILE_AT)
add("nul-in-key", {"s.yaml": b"dura\x00tion: 10\n"}, ["check", "s.yaml"], 2, "a control character (0x00)",
    r"^racsim: error: s\.yaml:1:5: ")
add("escape-sequence", {"s.yaml": b"name: \x1b[2J\n"}, ["check", "s.yaml"], 2, "a control character (0x1b)", FILE_AT)
add("utf16-bom-text", {"s.yaml": "duration: 10\n".encode("utf-16")}, ["check", "s.yaml"], 2, "",
    r"^racsim: error: s\.yaml")
add("five-megabytes", {"s.yaml": [("# " + "x" * 1000 + "\n", 5200)]}, ["check", "s.yaml"], 2,
    "is larger than 4 MiB", FILE_ONLY)

# ---- 2. Misspelt keys at every depth -----------------------------------------------------------
typos = [
    ("duration: 10", "duraton: 10", "duraton", "duration"),
    ("name: ch3", "nmae: ch3", "nmae", "name"),
    ("description:", "descripton:", "descripton", "description"),
    ("plant: {m1", "plnat: {m1", "plnat", "plant"),
    ("{m1: 15.91", "{m11: 15.91", "m11", "m1"),
    ("damping: [", "dampng: [", "dampng", "damping"),
    ("g0: 9.81", "g00: 9.81", "g00", "g0"),
    ("trajectory:", "trajectroy:", "trajectroy", "trajectory"),
    ("- cos: [{b: 1, omega: 5}]", "- coss: [{b: 1, omega: 5}]", "coss", "cos"),
    ("{b: 1, omega: 5}", "{b: 1, omgea: 5}", "omgea", "omega"),
    ("events:", "evnets:", "evnets", "events"),
    ("{t: 2, param: m2, scale: 2}", "{t: 2, parm: m2, scale: 2}", "parm", "param"),
    ("{t: 2, param: m2, scale: 2}", "{t: 2, param: m2, scael: 2}", "scael", "scale"),
    ("controller:", "controler:", "controler", "controller"),
    ("scheme: slotine_li", "schema: slotine_li", "schema", "scheme"),
    ("lambda: 20", "lamda: 20", "lamda", "lambda"),
    ("tasks:", "taks:", "taks", "tasks"),
    ("{period: 0.002, delay_samples: 1}", "{perod: 0.002, delay_samples: 1}", "perod", "period"),
    ("{period: 0.002, delay_samples: 1}", "{period: 0.002, delay_sample: 1}", "delay_sample", "delay_samples"),
    ("feedforward: {regressor", "feedfoward: {regressor", "feedfoward", "feedforward"),
    ("{regressor: coupled7", "{regresor: coupled7", "regresor", "regressor"),
    ("rho: 0, x0", "rh0: 0, x0", "rh0", "rho"),
    ("x0: zero}", "xo: zero}", "xo", "x0"),
    ("adaptation: {P: 20}", "adaption: {P: 20}", "adaption", "adaptation"),
    ("feedback: {K1:", "fedback: {K1:", "fedback", "feedback"),
    ("{K1: [360", "{K: [360", "K", "K1"),
    ("integrator: {method", "integrater: {method", "integrater", "integrator"),
    ("{method: rk45", "{methd: rk45", "methd", "method"),
    ("step: 0.0005}", "stp: 0.0005}", "stp", "step"),
    ("\nexpect:", "\nexpcet:", "expcet", "expect"),
    ("  status: completed", "  stauts: completed", "stauts", "status"),
    ("max_abs_e: {below", "max_abs_err: {below", "max_abs_err", "max_abs_e"),
    ("{below: 0.01}", "{belwo: 0.01}", "belwo", "below"),
    ("max_integrator_error:", "max_integrator_eror:", "max_integrator_eror", "max_integrator_error"),
]
for i, (old, new, typo, right) in enumerate(typos):
    yaml_case(f"typo-{typo}", base_with(old, new), f'unknown key "{typo}"; did you mean "{right}"?')
extra_keys = [
    ("noise", "noise: {q: 1e-4, sed: 3}\n", "sed", "seed"),
    ("quantization", "noise: {quantization: {qq: 0.001}}\n", "qq", "q"),
    ("logging", "logging: {perod: 0.01}\n", "perod", "period"),
    ("limits", "limits: {e_mx: 1}\n", "e_mx", "e_max"),
    ("metrics", "metrics: {settle_tim: 1}\n", "settle_tim", "settle_time"),
    ("initial", "initial: {qq: [0, 0]}\n", "qq", "q"),
    ("disturbance", "disturbance: {constnt: [1, 1]}\n", "constnt", "constant"),
    ("coulomb", "plant: {coulomb: {Dcc: [1, 1]}}\n", "Dcc", "Dc"),
    ("integrator-rtol", "integrator: {rtl: 1e-6}\n", "rtl", "rtol"),
    ("saturation-typo", "saturaton: 100\n", "saturaton", "saturation"),
]
for name, text, typo, right in extra_keys:
    yaml_case(f"typo-{name}", text, f'unknown key "{typo}"; did you mean "{right}"?')

# ---- 3. Wrong types, key by key ---------------------------------------------------------------
wrong_types = [
    ("duration: 10", "duration: ten", "expected a positive number (s)"),
    ("duration: 10", "duration: [10]", "expected a positive number"),
    ("duration: 10", "duration: {s: 10}", "expected a positive number"),
    ("duration: 10", "duration:", "expected a positive number"),
    ("duration: 10", "duration: true", "expected a positive number"),
    ("duration: 10", 'duration: "10 s"', "expected a positive number"),
    ("name: ch3_slotine_single_zero", "name: [a, b]", "expected a string"),
    ("name: ch3_slotine_single_zero", "name: {a: 1}", "expected a string"),
    ("m1: 15.91", "m1: heavy", "expected a positive number (kg)"),
    ("m1: 15.91", "m1: [15.91]", "expected a positive number"),
    ("damping: [10.8, 3.2]", "damping: 10.8", "expected a list"),
    ("damping: [10.8, 3.2]", "damping: [a, b]", "expected"),
    ("damping: [10.8, 3.2]", "damping: {x: 1}", "expected a list"),
    ("trajectory:\n  - cos: [{b: 1, omega: 5}]     # r1 = cos 5t\n  - cos: [{b: 1, omega: 3}]     # r2 = cos 3t",
     "trajectory: 5", "expected a list"),
    ("- cos: [{b: 1, omega: 5}]", "- cos: 5", "expected a list"),
    ("{b: 1, omega: 5}", "{b: one, omega: 5}", "expected a number"),
    ("events:\n  - {t: 2, param: m2, scale: 2}", "events: {t: 2}", "expected a list"),
    ("{t: 2, param: m2, scale: 2}", "{t: soon, param: m2, scale: 2}", "expected a number >= 0 (s)"),
    ("{t: 2, param: m2, scale: 2}", "{t: 2, param: [m2], scale: 2}", "expected a string"),
    ("{t: 2, param: m2, scale: 2}", "{t: 2, param: m2, scale: twice}", "expected a number"),
    ("scheme: slotine_li", "scheme: [slotine_li]", "expected a string"),
    ("lambda: 20", "lambda: fast", "expected a positive number (1/s)"),
    ("lambda: 20", "lambda: [[20, 1], [0, 20]]", "expected a diagonal matrix"),
    ("lambda: 20", "lambda: [[20, 0], [0]]", "expected a row of 2 numbers"),
    ("{period: 0.002, delay_samples: 1}", "{period: 0.002, delay_samples: 1.5}", "expected an integer"),
    ("{period: 0.002, delay_samples: 1}", "{period: 0.002, delay_samples: one}", "expected an integer"),
    ("{period: 0.002, delay_samples: 1}", "{period: 2ms, delay_samples: 1}", "expected a positive number (s)"),
    ("{period: 0.002, delay_samples: 1}", "{period: 0.002, delay_samples: 99999999999}", "expected an integer"),
    ("x0: zero}", "x0: none}", "expected zero, true, a list of values"),
    ("x0: zero}", "x0: {fraction: 1}}", "expected zero, true, a list of values"),
    ("adaptation: {P: 20}", "adaptation: {P: lots}", "expected"),
    ("adaptation: {P: 20}", "adaptation: 20", "expected a mapping"),
    ("feedback: {K1: [360, 105]}", "feedback: {K1: {a: 1}}", "expected a scalar, a list or a diagonal matrix"),
    ("feedback: {K1: [360, 105]}", "feedback: {K1: []}", "expected a scalar, a list or a diagonal matrix"),
    ("integrator: {method: rk45, step: 0.0005}", "integrator: rk45", "expected a mapping"),
    ("step: 0.0005}", "step: fine}", "expected a positive number (s)"),
    ("  status: completed", "  status: [completed]", "expected a string"),
    ("max_abs_e: {below: 0.01}", "max_abs_e: 0.01", "expected a mapping"),
    ("max_abs_e: {below: 0.01}", "max_abs_e: {below: small}", "expected"),
]
for i, (old, new, says) in enumerate(wrong_types):
    yaml_case(f"type-{i + 1:02d}", base_with(old, new), says)
yaml_case("type-seed-negative", "noise: {seed: -1}\n", "expected a non-negative integer (64 bit)")
yaml_case("type-seed-too-big", "noise: {seed: 99999999999999999999}\n", "expected a non-negative integer (64 bit)")
yaml_case("type-seed-float", "noise: {seed: 1.5}\n", "expected a non-negative integer (64 bit)")
yaml_case("type-seed-hex", "noise: {seed: 0x10}\n", "expected a non-negative integer (64 bit)")
yaml_case("type-prestart", "controller: {prestart: maybe}\n", "expected true or false")
yaml_case("type-noise-type", "noise: {type: pink}\n", "expected one of uniform, gaussian")

# ---- 4. NaN and Inf in every spelling -----------------------------------------------------------
spellings = [".nan", ".NaN", ".NAN", "nan", "NaN", "-.nan", ".inf", ".Inf", ".INF", "+.inf", "-.inf", "inf",
             "Infinity", "1e999", "-1e999", "1e400"]
for sp in spellings:
    yaml_case(f"nonfinite-duration-{sp}", base_with("duration: 10", f"duration: {sp}"), "expected")
for key, key_old, key_new in [("m2", "m2: 11.36", "m2: @"), ("lambda", "lambda: 20", "lambda: @"),
                              ("step", "step: 0.0005}", "step: @}"), ("P", "{P: 20}", "{P: @}"),
                              ("K1", "{K1: [360, 105]}", "{K1: [360, @]}"), ("b", "{b: 1, omega: 5}", "{b: @, omega: 5}"),
                              ("t", "{t: 2,", "{t: @,")]:
    for sp in [".nan", ".inf", "-.inf", "1e999"]:
        yaml_case(f"nonfinite-{key}-{sp}", base_with(key_old, key_new.replace("@", sp)), "expected")

# ---- 5. Values out of range ---------------------------------------------------------------------
ranges = [
    ("duration: 10", "duration: 0", "expected a positive number (s)"),
    ("duration: 10", "duration: -5", "expected a positive number (s)"),
    ("duration: 10", "duration: 1e-300", "expected a positive multiple of integrator.step"),
    ("duration: 10", "duration: 0.0003", "expected a positive multiple of integrator.step"),
    ("duration: 10", "duration: 10.0001", "expected a positive multiple of integrator.step"),
    ("m1: 15.91", "m1: 0", "expected a positive number (kg)"),
    ("m2: 11.36", "m2: -11.36", "expected a positive number (kg)"),
    ("l1: 0.432", "l1: -0.4", "expected a positive number (m)"),
    ("step: 0.0005}", "step: 0}", "expected a positive number (s)"),
    ("step: 0.0005}", "step: -0.0005}", "expected a positive number (s)"),
    ("step: 0.0005}", "step: 1e12}", "expected a positive multiple of integrator.step (1e+12 s)"),
    ("step: 0.0005}", "step: 0.0003}", "expected a positive multiple of integrator.step"),
    ("{period: 0.002, delay_samples: 1}", "{period: 0, delay_samples: 1}", "expected a positive number (s)"),
    ("{period: 0.002, delay_samples: 1}", "{period: 0.0001, delay_samples: 1}",
     "expected a positive multiple of integrator.step"),
    ("{period: 0.002, delay_samples: 1}", "{period: 0.002, delay_samples: -1}", "expected an integer from 0 to 1000"),
    ("{period: 0.002, delay_samples: 1}", "{period: 0.002, delay_samples: 1000000}",
     "expected an integer from 0 to 1000 (samples)"),
    ("lambda: 20", "lambda: 0", "expected a positive number (1/s)"),
    ("lambda: 20", "lambda: -20", "expected a positive number (1/s)"),
    ("{t: 2, param: m2, scale: 2}", "{t: -1, param: m2, scale: 2}", "expected a number >= 0 (s)"),
    ("{t: 2, param: m2, scale: 2}", "{t: 2.0001, param: m2, scale: 2}", "expected a multiple of integrator.step"),
    ("{t: 2, param: m2, scale: 2}", "{t: 2, param: m2, scale: 0}", "the event leaves m2 at 0"),
    ("{t: 2, param: m2, scale: 2}", "{t: 2, param: m2, scale: -1}", "the event leaves m2 at -11.36"),
    ("{t: 2, param: m2, scale: 2}", "{t: 2, param: m2, set: 0}", "the event leaves m2 at 0"),
    ("{t: 2, param: m2, scale: 2}", "{t: 2, param: m2, set: -3}", "it must stay positive"),
    ("{t: 2, param: m2, scale: 2}", "{t: 2, param: m2, add: -11.36}", "the event leaves m2 at 0"),
    ("{t: 2, param: m2, scale: 2}", "{t: 2, param: m1, add: -20}", "the event leaves m1 at -4.09"),
    ("{t: 2, param: m2, scale: 2}", "{t: 2, param: l2, scale: 0}", "the event leaves l2 at 0"),
    ("{t: 2, param: m2, scale: 2}", "{t: 2, param: m2, scale: 2}\n  - {t: 4, param: m2, add: -30}",
     "the event leaves m2 at -7.28"),
    ("{t: 2, param: m2, scale: 2}", "{t: 2, param: m9, scale: 2}", "did you mean \"m1\""),
    ("{t: 2, param: m2, scale: 2}", "{t: 2, param: m2}", "an event needs exactly one of set, scale, add"),
    ("{t: 2, param: m2, scale: 2}", "{t: 2, param: m2, scale: 2, add: 1}", "an event needs exactly one of set, scale, add"),
        ("{method: rk45", "{method: rk5", "did you mean \"rk45\""),
    ("{method: rk45", "{method: euler", "expected one of auto, rk45, rk4, rk45_adaptive"),
    ("scheme: slotine_li", "scheme: slotine_l", "did you mean \"slotine_li\""),
    ("scheme: slotine_li", "scheme: lqr", "expected one of"),
    ("{regressor: coupled7", "{regressor: coupled8", "did you mean \"coupled7\""),
    ("{K1: [360, 105]}", "{K1: [360, 105, 1]}", "expected"),
    ("{K1: [360, 105]}", "{K1: -360}", "expected"),
    ("{P: 20}", "{P: -20}", "expected"),
    ("damping: [10.8, 3.2]", "damping: [10.8, 3.2, 1]", "expected 2 values"),
    ("damping: [10.8, 3.2]", "damping: [10.8]", "expected 2 values"),
    ("  max_integrator_error: {below: 1e-8}", "  max_integrator_error: {below: [1e-8, 1e-8]}", "expected one value"),
    ("  status: completed", "  status: finished", "expected one of completed, diverged"),
]
for i, (old, new, says) in enumerate(ranges):
    yaml_case(f"range-{i + 1:02d}", base_with(old, new), says)
more = [
    ("drift-window", "metrics: {drift_window: 2}\n", "expected a positive number <= 1"),
    ("settle-after-end", "duration: 1\nmetrics: {settle_time: 5}\n", "expected less than duration"),
    ("rtol-zero", "integrator: {rtol: 0}\n", "expected a positive number"),
    ("atol-negative", "integrator: {atol: -1e-9}\n", "expected a positive number"),
    ("logging-period-zero", "logging: {period: 0}\n", "expected a positive number (s)"),
    ("logging-period-off-step", "logging: {period: 0.0007}\n", "expected a positive multiple of integrator.step"),
    ("noise-negative", "noise: {q: -1e-4}\n", "expected a number >= 0 (rad)"),
    ("saturation-zero", "saturation: 0\n", "expected a positive number (N*m)"),
    ("e-max-zero", "limits: {e_max: 0}\n", "expected a positive number (rad)"),
    ("initial-q-size", "initial: {q: [0, 0, 0]}\n", "expected 2 values, one per joint"),
    ("initial-qd-size", "initial: {qd: [0]}\n", "expected 2 values, one per joint"),
    ("trajectory-size", "trajectory:\n  - cos: [{b: 1, omega: 5}]\n", "expected one entry per joint"),
    ("noise-size", "noise: {q: [1e-4, 1e-4, 1e-4]}\n", "expected a scalar or 2 values, one per joint"),
    ("saturation-size", "saturation: [100, 100, 100]\n", "expected a scalar or 2 values, one per joint"),
    ("plant-type", "plant: {type: rigid3}\n", "did you mean \"rigid2\""),
    ("plant-type-list", "plant: {type: [rigid2]}\n", "expected a string"),
    ("msd-scheme-on-arm", "controller: {scheme: str, str: {theta0: [1, 1, 1, 1]}}\n", "schemes str and mrac are for plant type msd"),
    ("block-not-of-scheme", "controller: {scheme: pd, feedforward: {rho: 1}}\n", "not a block of scheme pd"),
    ("no-k2-pid", "controller: {scheme: pid}\n", "required (the thesis gives no default for K2)"),
    ("unknown-task-of-block", "controller: {feedback: {task: fast}}\n", "expected one of"),
    ("unused-task", "controller: {tasks: {fedback: {period: 0.004}}}\n", "task \"fedback\" runs no block; did you mean \"feedback\"?"),
    ("unused-task-2", "controller: {tasks: {spare: {period: 0.004}}}\n", "task \"spare\" runs no block"),
    ("index-patch-out-of-range", "trajectory: {5: {cos: []}}\n", "expected a list, or a mapping from indices"),
    ("index-patch-huge", "trajectory: {99999999999999999999: {cos: []}}\n", "expected a list, or a mapping from indices"),
    ("duration-huge", "duration: 1e300\n", "steps, more than racsim counts"),
    ("urdf-missing", "plant: {type: serial, urdf: nowhere.urdf}\n", "cannot open the URDF file"),
    ("dh-row-length", "plant: {type: serial, dh: [[0, 1]], links: [{m: 1}]}\n", "expected"),
]
for name, text, says in more:
    yaml_case(name, text, says)

# ---- 6. Sizes: refused by run before any work, with the flag that raises them --------------------
sizes = [
    ("duration-1e9", ["run", "s.yaml", "--set", "duration=1e9"], "more than the limit of 1e+08 (raise it with --max-steps N)"),
    ("step-1e-12", ["run", "s.yaml", "--set", "integrator.step=1e-12", "--set", "controller.tasks.feedback.period=1e-12",
                    "--set", "controller.tasks.feedforward.period=1e-12", "--set", "events=[]"],
     "raise it with --max-steps N"),
    ("log-bytes", ["run", "s.yaml", "--set", "duration=40000", "--max-steps", "1e9"],
     "more than the limit of 2 GiB (log less often with logging.period, or raise it with --max-log-bytes SIZE)"),
    ("log-bytes-flag", ["run", "s.yaml", "--set", "duration=10", "--max-log-bytes", "100K"], "more than the limit of 100 KiB"),
    ("max-steps-flag", ["run", "s.yaml", "--max-steps", "1000"], "more than the limit of 1e+03"),
    ("sweep-steps", ["sweep", "s.yaml", "--grid", "duration=10,1e9", "-o", "w.h5"], "run 1 (duration=1e9)"),
    ("bound-steps", ["bound", "s.yaml", "--param", "duration", "--lo", "1", "--hi", "1e9"], "raise it with --max-steps N"),
]
for name, args, says in sizes:
    add("size-" + name, {"s.yaml": BASE}, args, 2, says, r"^racsim: error: (s\.yaml:\d+:\d+|--set|run \d+)")

# ---- 7. --set overrides --------------------------------------------------------------------------
sets = [
    ("no-equals", "duration", "expected PATH=VALUE"),
    ("empty-path", "=5", "expected PATH=VALUE"),
    ("trailing-dot", "duration.=5", "empty component in the key path"),
    ("leading-dot", ".duration=5", "empty component in the key path"),
    ("double-dot", "controller..lambda=5", "empty component in the key path"),
    ("huge-index", "trajectory.99999999999999999999.cos=[]", "index out of range (the list has 2 entries)"),
    ("index-out-of-range", "trajectory.7.cos=[]", "index out of range (the list has 2 entries)"),
    ("parent-not-map", "duration.x=5", "the parent is not a mapping"),
    ("invalid-yaml", "duration=[1", "not valid YAML"),
    ("second-document", "duration=5\n---\nx: 1", "a second YAML document"),
    ("alias-cycle", "plant=&a [*a]", "an alias inside the node its anchor names"),
    ("alias-bomb", "plant=" + laughs(8, 8).replace("\n", ", ").rstrip(", ").join(["{", "}"]), "nodes with the aliases expanded"),
    ("tag", "duration=!!float 5", "an explicit tag"),
    ("unclosed-quote", 'name="abc', "not valid YAML"),
    ("unknown-key", "controller.adaptaton.P=5", "did you mean \"adaptation\""),
    ("unused-task", "controller.tasks.fedback.period=0.004", "task \"fedback\" runs no block; did you mean \"feedback\"?"),
    ("wrong-type", "duration=ten", "expected a positive number (s)"),
    ("nan", "controller.lambda=.nan", "expected a finite number"),
    ("negative", "plant.m1=-1", "expected a positive number (kg)"),
    ("deep", "plant=" + "[" * 100 + "]" * 100, "nested more than 64 levels deep"),
]
for name, assignment, says in sets:
    add("set-" + name, {"s.yaml": BASE}, ["check", "s.yaml", "--set", assignment], 2, says, r"^racsim: error: --set ")

# ---- 8. The command line -------------------------------------------------------------------------
S = {"s.yaml": BASE}
cli = [
    ("no-command", [], "expected a command", r"^racsim: error: expected a command"),
    ("unknown-command", ["rnu"], "did you mean \"run\"?", r"^racsim: error: unknown command"),
    ("unknown-option", ["run", "s.yaml", "--frobnicate"], "unrecognised option", r"^racsim: error: "),
    ("option-missing-value", ["run", "s.yaml", "-o"], "", r"^racsim: error: "),
    ("two-scenarios", ["run", "s.yaml", "t.yaml"], "", r"^racsim: error: "),
    ("empty-scenario-run", ["run", ""], "the SCENARIO argument is empty", r"^racsim: error: "),
    ("empty-scenario-sweep", ["sweep", "", "--grid", "duration=1", "-o", "w.h5"], "the SCENARIO argument is empty",
     r"^racsim: error: "),
    ("check-without-scenario", ["check"], "expected a SCENARIO file", r"^racsim: error: check"),
    ("missing-file", ["check", "nowhere.yaml"], "cannot open the scenario file: No such file or directory",
     r"^racsim: error: nowhere\.yaml: "),
    ("folder-as-scenario", ["check", "."], "is a folder, not a scenario file", r"^racsim: error: \.: "),
    ("dev-zero", ["check", "/dev/zero"], "is larger than 4 MiB", r"^racsim: error: /dev/zero: "),
    ("seed-negative", ["run", "s.yaml", "--seed", "-1"], "", r"^racsim: error: "),
    ("seed-text", ["run", "s.yaml", "--seed", "abc"], "--seed: expected a non-negative integer", r"^racsim: error: --seed"),
    ("seed-overflow", ["run", "s.yaml", "--seed", "99999999999999999999"], "--seed: out of range", r"^racsim: error: --seed"),
    ("max-steps-text", ["run", "s.yaml", "--max-steps", "many"], "expected a positive whole count", r"^racsim: error: --max-steps"),
    ("max-steps-zero", ["run", "s.yaml", "--max-steps", "0"], "expected a positive whole count", r"^racsim: error: --max-steps"),
    ("max-log-bytes-unit", ["run", "s.yaml", "--max-log-bytes", "4X"], "expected a positive size in whole bytes", r"^racsim: error: --max-log-bytes"),
    ("max-steps-fraction", ["run", "s.yaml", "--max-steps", "1000.5"], "expected a positive whole count",
     r"^racsim: error: --max-steps"),
    ("sweep-no-output", ["sweep", "s.yaml", "--grid", "duration=1"], "-o SWEEP.h5 is required", r"^racsim: error: sweep"),
    ("sweep-no-grid", ["sweep", "s.yaml", "-o", "w.h5"], "give at least one --grid, --zip or --sample", r"^racsim: error: sweep"),
    ("grid-no-equals", ["sweep", "s.yaml", "--grid", "duration", "-o", "w.h5"], "expected PATH=VALUES", r"^racsim: error: --grid"),
    ("grid-lin-two-args", ["sweep", "s.yaml", "--grid", "controller.adaptation.P=lin(1,2)", "-o", "w.h5"],
     "with three arguments", r"^racsim: error: --grid"),
    ("grid-lin-zero", ["sweep", "s.yaml", "--grid", "controller.adaptation.P=lin(1,2,0)", "-o", "w.h5"],
     "n must be a positive integer", r"^racsim: error: --grid"),
    ("grid-lin-fraction", ["sweep", "s.yaml", "--grid", "controller.adaptation.P=lin(1,2,2.5)", "-o", "w.h5"],
     "n must be a positive integer", r"^racsim: error: --grid"),
    ("grid-lin-huge", ["sweep", "s.yaml", "--grid", "controller.adaptation.P=lin(1,40,100000000000)", "-o", "w.h5"],
     "more than the limit of 1000000 (raise it with --max-runs N)", r"^racsim: error: --grid"),
    ("grid-product-huge", ["sweep", "s.yaml", "--grid", "controller.adaptation.P=lin(1,40,1001)", "--grid",
                           "controller.lambda=lin(1,40,1000)", "-o", "w.h5"], "more than the limit of 1000000",
     r"^racsim: error: sweep: the grid"),
    ("grid-max-runs-flag", ["sweep", "s.yaml", "--grid", "controller.adaptation.P=lin(1,40,10)", "--max-runs", "5",
                            "-o", "w.h5"], "more than the limit of 5", r"^racsim: error: --grid"),
    ("grid-log-negative", ["sweep", "s.yaml", "--grid", "controller.adaptation.P=log(-1,10,3)", "-o", "w.h5"],
     "log(a,b,n) needs a, b > 0", r"^racsim: error: --grid"),
    ("grid-nan", ["sweep", "s.yaml", "--grid", "controller.adaptation.P=lin(nan,10,3)", "-o", "w.h5"],
     "expected a number", r"^racsim: error: --grid"),
    ("grid-empty-value", ["sweep", "s.yaml", "--grid", "controller.adaptation.P=1,,2", "-o", "w.h5"],
     "empty value in the list", r"^racsim: error: --grid"),
    ("grid-swept-twice", ["sweep", "s.yaml", "--grid", "duration=1,2", "--grid", "duration=3", "-o", "w.h5"],
     "is swept twice", r"^racsim: error: sweep"),
    ("zip-lengths", ["sweep", "s.yaml", "--zip", "duration=1,2", "--zip", "controller.lambda=3", "-o", "w.h5"],
     "the other --zip axes have", r"^racsim: error: --zip"),
    ("grid-bad-value", ["sweep", "s.yaml", "--grid", "controller.adaptation.P=1,-2", "-o", "w.h5"],
     "run 1 (controller.adaptation.P=-2)", r"^racsim: error: run 1"),
    ("shard-zero", ["sweep", "s.yaml", "--grid", "duration=1", "--shard", "0/2", "-o", "w.h5"], "expected i/N",
     r"^racsim: error: --shard"),
    ("shard-over", ["sweep", "s.yaml", "--grid", "duration=1", "--shard", "3/2", "-o", "w.h5"], "expected i/N",
     r"^racsim: error: --shard"),
    ("shard-text", ["sweep", "s.yaml", "--grid", "duration=1", "--shard", "a/b", "-o", "w.h5"], "expected i/N",
     r"^racsim: error: --shard"),
    ("shard-overflow", ["sweep", "s.yaml", "--grid", "duration=1", "--shard", "1/99999999999999", "-o", "w.h5"],
     "expected i/N", r"^racsim: error: --shard"),
    ("jobs-negative", ["sweep", "s.yaml", "--grid", "duration=1", "-j", "-3", "-o", "w.h5"], "expected 1 to 1024",
     r"^racsim: error: -j"),
    ("jobs-fork-bomb", ["sweep", "s.yaml", "--grid", "duration=1", "-j", "100000", "-o", "w.h5"], "expected 1 to 1024",
     r"^racsim: error: -j"),
    ("timeout-negative", ["sweep", "s.yaml", "--grid", "duration=1", "--timeout", "-1", "-o", "w.h5"],
     "expected seconds >= 0", r"^racsim: error: --timeout"),
    ("timeout-nan", ["bound", "s.yaml", "--param", "controller.adaptation.P", "--lo", "1", "--hi", "2", "--timeout",
                     "nan"], "expected seconds >= 0", r"^racsim: error: --timeout"),
    ("bound-no-param", ["bound", "s.yaml", "--lo", "1", "--hi", "2"], "--param PATH is required", r"^racsim: error: bound"),
    ("bound-hi-below-lo", ["bound", "s.yaml", "--param", "controller.adaptation.P", "--lo", "2", "--hi", "1"],
     "expected --hi > --lo", r"^racsim: error: bound"),
    ("bound-log-negative", ["bound", "s.yaml", "--param", "controller.adaptation.P", "--lo", "-1", "--hi", "1", "--log"],
     "--log needs --lo > 0", r"^racsim: error: bound"),
    ("bound-rtol", ["bound", "s.yaml", "--param", "controller.adaptation.P", "--lo", "1", "--hi", "2", "--rtol", "0"],
     "--rtol must be positive", r"^racsim: error: bound"),
    ("bound-saturated", ["bound", "s.yaml", "--param", "controller.adaptation.P", "--lo", "1", "--hi", "2",
                         "--saturated-max", "2"], "is a fraction in [0, 1]", r"^racsim: error: bound"),
    ("bound-bad-end", ["bound", "s.yaml", "--param", "controller.adaptation.P", "--lo", "-5", "--hi", "2"],
     "expected", r"^racsim: error: run 0"),
    ("merge-nothing", ["merge"], "expected SHARD.h5... -o SWEEP.h5", r"^racsim: error: merge"),
    ("merge-not-hdf5", ["merge", "s.yaml", "-o", "m.h5"], "cannot open as HDF5", r"^racsim: error: s\.yaml: "),
    ("merge-missing", ["merge", "none.h5", "-o", "m.h5"], "cannot open: No such file or directory",
     r"^racsim: error: none\.h5: "),
]
for name, args, says, at in cli:
    add("cli-" + name, dict(S), args, 2, says, at)

# ---- 9. Output paths: only regular files, never an input ----------------------------------------
outs = [
    ("dev-null", ["run", "s.yaml", "-o", "/dev/null"], 2, "/dev/null is a character device; racsim writes only regular files",
     r"^racsim: error: -o /dev/null: "),
    ("folder", ["run", "s.yaml", "-o", "."], 2, "is a folder; racsim writes only regular files", r"^racsim: error: -o \.: "),
    ("the-scenario", ["run", "s.yaml", "-o", "s.yaml"], 2, "that is the input s.yaml", r"^racsim: error: -o s\.yaml: "),
    ("missing-folder", ["run", "s.yaml", "-o", "no/such/x.h5"], 2, "does not exist", r"^racsim: error: -o no/such/x\.h5: "),
    ("sweep-dev-null", ["sweep", "s.yaml", "--grid", "duration=1", "-o", "/dev/null"], 2, "is a character device",
     r"^racsim: error: -o /dev/null: "),
    ("sweep-the-scenario", ["sweep", "s.yaml", "--grid", "duration=1", "-o", "s.yaml"], 2, "that is the input",
     r"^racsim: error: -o s\.yaml: "),
    ("bound-dev-null", ["bound", "s.yaml", "--param", "controller.adaptation.P", "--lo", "1", "--hi", "2", "-o", "/dev/null"],
     2, "is a character device", r"^racsim: error: -o /dev/null: "),
    ("bound-the-scenario", ["bound", "s.yaml", "--param", "controller.adaptation.P", "--lo", "1", "--hi", "2", "-o", "s.yaml"],
     2, "that is the input", r"^racsim: error: -o s\.yaml: "),
    ("name-too-long", ["run", "s.yaml", "-o", "x" * 300 + ".h5"], 4, "File name too long", r"^racsim: error: cannot create"),
]
for name, args, code, says, at in outs:
    add("out-" + name, dict(S), args, code, says, at)
add("out-link-to-scenario", {"s.yaml": BASE, "@link:o.h5": "s.yaml"}, ["run", "s.yaml", "-o", "o.h5"], 2,
    "that is the input s.yaml", r"^racsim: error: -o o\.h5: ")
add("out-link-loop", {"s.yaml": BASE, "@link:o.h5": "p.h5", "@link:p.h5": "o.h5"}, ["run", "s.yaml", "-o", "o.h5"], 2,
    "too many levels of symbolic links", r"^racsim: error: -o o\.h5: ")
add("fifo-without-writer", {"s.yaml": BASE, "@fifo:p.yaml": ""}, ["check", "p.yaml"], 2,
    "expected a mapping of scenario keys", r"^racsim: error: p\.yaml")
add("out-trailing-slash", dict(S), ["run", "s.yaml", "-o", "x.h5/"], 2, "names a folder", r"^racsim: error: -o x\.h5/: ")
add("out-parent-is-a-file", dict(S), ["run", "s.yaml", "-o", "s.yaml/x.h5"], 2, "s.yaml is not a folder",
    r"^racsim: error: -o s\.yaml/x\.h5: ")
add("out-csv-is-a-link-to-the-h5", {"s.yaml": BASE, "@link:a.csv": "a.h5"},
    ["sweep", "s.yaml", "--grid", "duration=0.1,0.2", "-o", "a.h5"], 2, "are the same file", r"^racsim: error: its CSV a\.csv")
add("out-keep-runs-is-a-file", dict(S), ["sweep", "s.yaml", "--grid", "duration=0.1", "--keep-runs", "s.yaml", "-o", "w.h5"],
    2, "is a file, not a folder", r"^racsim: error: --keep-runs s\.yaml: ")
add("out-summary-is-a-run-file", dict(S), ["sweep", "s.yaml", "--grid", "duration=0.1", "--keep-runs", ".", "-o",
                                           "run_0.h5"], 2, "writes its runs' files under that name",
    r"^racsim: error: -o ")
add("out-keep-runs-not-made-on-bad-input", dict(S), ["sweep", "s.yaml", "--grid", "duration=1,2", "--keep-runs", "newdir",
                                                     "-j", "-3", "-o", "a.h5"], 2, "expected 1 to 1024", r"^racsim: error: -j")
URDF = open(os.path.join(ROOT, "scenarios/serial/puma560.urdf"), encoding="utf-8").read()
add("out-the-urdf-sweep", {"u.yaml": "plant: {type: serial, urdf: arm.urdf}\ncontroller: {scheme: pd, feedback: {K1: 100}}\n",
                           "arm.urdf": URDF}, ["sweep", "u.yaml", "--grid", "duration=0.1,0.2", "-o", "arm.urdf"], 2,
    "that is the input", r"^racsim: error: -o arm\.urdf: ")
add("out-the-urdf-bound", {"u.yaml": "plant: {type: serial, urdf: arm.urdf}\ncontroller: {scheme: pd, feedback: {K1: 100}}\n",
                           "arm.urdf": URDF}, ["bound", "u.yaml", "--param", "controller.feedback.K1", "--lo", "1", "--hi",
                                               "10", "-o", "arm.urdf"], 2, "that is the input", r"^racsim: error: -o arm\.urdf: ")
add("utf8-lead-f8", {"s.yaml": b"name: a\xf8\x80\x80b\n"}, ["check", "s.yaml"], 2, "not UTF-8 text", FILE_AT)
add("utf8-lead-ff", {"s.yaml": b"name: \xff\n"}, ["check", "s.yaml"], 2, "not UTF-8 text", FILE_AT)
yaml_case("unclosed-quote-after-anchor", 'name: &x "abc\n', "a quoted string with no closing \"")
yaml_case("event-infinite-mass", base_with("{t: 2, param: m2, scale: 2}",
                                           "{t: 2, param: m2, scale: 1e308}\n  - {t: 3, param: m2, scale: 1e308}"),
          "it must stay positive and finite")
add("merge-run-file", {"s.yaml": BASE, "@run:r.h5": "s.yaml"}, ["merge", "r.h5", "-o", "m.h5"], 2,
    "not a racsim sweep summary (it is the file of one racsim run)", r"^racsim: error: r\.h5: ")
# plant.tool (issue 23): a tool on a link the arm does not have, a misspelt one, a short offset.
TWO = "plant: {type: serial, dh: [[0, 0.4, 0], [0, 0.3, 0]], links: [{m: 1}, {m: 1, name: hand}], tool: @}\n"
yaml_case("tool-link-misspelt", TWO.replace("@", "{link: hnad}"),
          'no link "hnad" in plant.dh; did you mean "hand"?', r"^racsim: error: s\.yaml:1:\d+: plant\.tool\.link: ")
yaml_case("tool-link-absent", TWO.replace("@", "{link: gripper}"), 'no link "gripper" in plant.dh',
          r"^racsim: error: s\.yaml:1:\d+: plant\.tool\.link: ")
yaml_case("tool-no-link", TWO.replace("@", "{xyz: [0, 0, 0.1]}"), "expected the name of the link")
yaml_case("tool-xyz-short", TWO.replace("@", "{link: hand, xyz: [0, 0.1]}"), "expected 3 values")
yaml_case("tool-rpy-nonfinite", TWO.replace("@", "{link: hand, rpy: [0, .nan, 0]}"), "expected a finite number")
yaml_case("tool-on-rigid2", "plant: {type: rigid2, tool: {link: a}}\n", "not a key of plant type rigid2")
# environment and ft_sensor (issue 23, item 3: docs/contact.md).
TOOLED = TWO.replace("@", "{link: hand, xyz: [0.1, 0, 0]}") + "controller: {scheme: pd, feedback: {K1: 100}}\n"
PLANE = "environment: {plane: @}\n"
yaml_case("contact-ok", TOOLED + PLANE.replace("@", "{point: [0, 0, -0.1], K_e: 1e5}") + "ft_sensor: {period: 0.001}\n",
          "", at=None, exit_code=0)
yaml_case("contact-negative-stiffness", TOOLED + PLANE.replace("@", "{K_e: -1e4}"), "expected a positive number (N/m), found \"-1e4\"",
          r"^racsim: error: s\.yaml:3:\d+: environment\.plane\.K_e: ")
yaml_case("contact-zero-normal", TOOLED + PLANE.replace("@", "{normal: [0, 0, 0]}"), "expected a nonzero finite vector",
          r"^racsim: error: s\.yaml:3:\d+: environment\.plane\.normal: ")
yaml_case("contact-negative-damping", TOOLED + PLANE.replace("@", "{B_e: -1}"), "expected a number >= 0",
          r"^racsim: error: s\.yaml:3:\d+: environment\.plane\.B_e: ")
yaml_case("contact-no-tool", TWO.replace(", tool: @", "") + "controller: {scheme: pd, feedback: {K1: 100}}\n" +
          PLANE.replace("@", "{K_e: 1e5}"), "an environment acts on the tool frame",
          r"^racsim: error: s\.yaml:3:\d+: environment: ")
yaml_case("contact-on-rigid2", "plant: {type: rigid2}\n" + PLANE.replace("@", "{K_e: 1e5}"),
          "an environment is for plant type serial", r"^racsim: error: s\.yaml:2:\d+: environment: ")
yaml_case("contact-misspelt-key", TOOLED + PLANE.replace("@", "{K_e: 1e5, mu: 0.2, slip_velocty: 0.01}"),
          'did you mean "slip_velocity"?', r"^racsim: error: s\.yaml:3:\d+: environment\.plane\.slip_velocty: ")
yaml_case("contact-no-surface", TOOLED + "environment: {}\n", "expected a surface: plane")
yaml_case("ft-sensor-period-off-step", TOOLED + PLANE.replace("@", "{K_e: 1e5}") + "ft_sensor: {period: 0.00075}\n",
          "expected a positive multiple of integrator.step", r"^racsim: error: s\.yaml:4:\d+: ft_sensor\.period: ")
yaml_case("ft-sensor-without-environment", TOOLED + "ft_sensor: {period: 0.001}\n",
          "a force/torque sensor measures the contact", r"^racsim: error: s\.yaml:3:\d+: ft_sensor: ")
yaml_case("ft-sensor-cutoff-above-nyquist", TOOLED + PLANE.replace("@", "{K_e: 1e5}") +
          "ft_sensor: {period: 0.001, cutoff: 600}\n", "below the sensor's Nyquist frequency",
          r"^racsim: error: s\.yaml:4:\d+: ft_sensor\.cutoff: ")
yaml_case("ft-sensor-misspelt-frame", TOOLED + PLANE.replace("@", "{K_e: 1e5}") + "ft_sensor: {frame: wrist}\n",
          "tool", r"^racsim: error: s\.yaml:4:\d+: ft_sensor\.frame: ")
# task_trajectory (issue 23, item 2): the thesis's two-link arm in its x-z plane (reach 0.864 m
# plus the tool), a task trajectory of its tool: an unreachable pose, a path that passes the
# stretched-out singularity, no tool, together with a joint trajectory, a misspelt segment key.
ARM2 = ("plant: {type: serial, base: {rpy: [1.5707963267948966, 0, 0]}, dh: [[0, 0.432, 0], [0, 0.432, 0]], "
        "links: [{m: 15.91}, {m: 11.36}]@}\ncontroller: {scheme: pd, feedback: {K1: [360, 105]}}\nduration: 1\n")
TOOL2 = ", tool: {link: link2, xyz: [0.05, 0, 0]}"
SEG = "task_trajectory:\n  components: [x, z]\n  segments:\n    - {type: line, t0: 0, t1: 1, from: {xyz: [0.5, 0, 0.3]}, to: {xyz: @}}\n"
TASK_AT = r"^racsim: error: s\.yaml:\d+:\d+: task_trajectory\.segments\.0: "
yaml_case("task-unreachable-pose", ARM2.replace("@", TOOL2) +
          "task_trajectory:\n  components: [x, z]\n  segments:\n    - {type: hold, t0: 0, t1: 1, pose: {xyz: [1.2, 0, 0.3]}}\n",
          "is not reachable: the inverse kinematics (x, z) did not converge", TASK_AT)
# The line ends 4 mm inside the reach (0.914 m): sigma_min of (x, z) falls to 0.034 m there.
yaml_case("task-singular-path", ARM2.replace("@", TOOL2) + SEG.replace("@", "[0.8593, 0, 0.3]") + "  ik: {sigma_min: 0.05}\n",
          "the path passes a singularity at t = ", TASK_AT)
yaml_case("task-without-tool", ARM2.replace("@", "") + SEG.replace("@", "[0.6, 0, 0.3]"),
          "a task trajectory needs plant.tool", r"^racsim: error: s\.yaml:\d+:\d+: task_trajectory: ")
yaml_case("task-with-trajectory", ARM2.replace("@", TOOL2) + SEG.replace("@", "[0.6, 0, 0.3]") +
          "trajectory:\n  - cos: [{b: 1, omega: 5}]\n  - cos: [{b: 1, omega: 3}]\n",
          "give trajectory (joint space) or task_trajectory, not both", r"^racsim: error: s\.yaml:\d+:\d+: task_trajectory: ")
yaml_case("task-segment-key-misspelt", ARM2.replace("@", TOOL2) +
          "task_trajectory:\n  components: [x, z]\n  segments:\n    - {type: line, t0: 0, t1: 1, form: {xyz: [0.5, 0, 0.3]}, to: {xyz: [0.6, 0, 0.3]}}\n",
          'did you mean "from"?', r"^racsim: error: s\.yaml:\d+:\d+: task_trajectory\.segments\.0\.form: ")
yaml_case("task-segment-discontinuous", ARM2.replace("@", TOOL2) + SEG.replace("@", "[0.6, 0, 0.3]") +
          "    - {type: line, t0: 1, t1: 2, from: {xyz: [0.6, 0, 0.32]}, to: {xyz: [0.5, 0, 0.3]}}\n",
          "the segment starts 0.02 m away from the previous segment's end",
          r"^racsim: error: s\.yaml:\d+:\d+: task_trajectory\.segments\.1\.from: ")
yaml_case("task-components-too-few", ARM2.replace("@", TOOL2) + SEG.replace("@", "[0.6, 0, 0.3]").replace("[x, z]", "[x]"),
          "1 task components (x) for an arm of 2 joints", r"^racsim: error: s\.yaml:\d+:\d+: task_trajectory\.components: ")
# The task-space laws (issue 23, item 4; docs/force_control.md): a selection that is not a
# projection, a force loop without a sensor to read, a task-space law without a tool.
HYBRID = TWO.replace("@", "{link: hand, xyz: [0.1, 0, 0]}") + PLANE.replace("@", "{point: [0, 0, -0.1], K_e: 1e5}")
yaml_case("hybrid-selection-not-a-projection", HYBRID + "ft_sensor: {period: 0.001}\n"
          "controller: {scheme: hybrid, task_space: {motion: [1, 1, 0.5, 1, 1, 1]}, task_motion: {Kp: 1, Kd: 1}, force: {Ki: 1}}\n",
          "found 0.5: the selection S = R diag(motion) R^T must be an orthogonal projection",
          r"^racsim: error: s\.yaml:\d+:\d+: controller\.task_space\.motion\.2: ")
yaml_case("hybrid-force-without-sensor", HYBRID +
          "controller: {scheme: hybrid, task_space: {motion: [1, 1, 0, 1, 1, 1]}, task_motion: {Kp: 1, Kd: 1}, force: {Ki: 1}}\n",
          "reads a force/torque sensor: it needs an ft_sensor and an environment", r"^racsim: error: s\.yaml:\d+:\d+: ft_sensor: ")
yaml_case("impedance-without-tool", TWO.replace(", tool: @", "").replace("tool: @", "") +
          "controller: {scheme: impedance, impedance: {K: 1000, D: 50}}\n",
          "they need plant type serial with a plant.tool", r"^racsim: error: s\.yaml:\d+:\d+: plant: ")
# A force loop whose reference never reaches its surface (the tool held 0.1 m above the table):
# located at the reference's key before the run, with the closest approach.
yaml_case("force-surface-never-reached", ARM2.replace("@", TOOL2).replace(
              "controller: {scheme: pd, feedback: {K1: [360, 105]}}",
              "controller: {scheme: hybrid, task_space: {motion: [1, 1, 0, 1, 1, 1]}, task_motion: {Kp: 1, Kd: 1}, force: {Ki: 1}}") +
          PLANE.replace("@", "{point: [0, 0, 0.2], K_e: 1e5}") + "ft_sensor: {period: 0.001}\n" +
          "task_trajectory:\n  components: [x, z]\n  segments:\n    - {type: hold, t0: 0, t1: 1, pose: {xyz: [0.6, 0, 0.3]}}\n",
          "the reference never reaches the surface (environment.plane) that the force loop (scheme hybrid) is to press on: "
          "its tool point stays above the plane at every integrator step (0 <= t <= 1 s); its closest approach is 0.1 m",
          r"^racsim: error: s\.yaml:\d+:\d+: task_trajectory: ")

out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "cases.jsonl")
with open(out, "w", encoding="utf-8") as f:
    for c in cases:
        f.write(json.dumps(c, ensure_ascii=False) + "\n")
print(f"{len(cases)} cases -> {out}")
