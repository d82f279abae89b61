"""racsim's commands from Python: run, sweep, bound, tune and ablate call the racsim executable
and return what the readers return for the file the command wrote (docs/python.md)."""
import os
import shutil
import subprocess
import tempfile
import warnings

from ._read import (FileError, read_ablation, read_analysis, read_bound, read_ensemble, read_run, read_sweep,
                    read_tune)


class RacsimError(RuntimeError):
    """racsim refused or failed: `returncode` is its exit code (2: bad input), `stderr` its message."""

    def __init__(self, returncode, stderr):
        super().__init__("racsim exited %d: %s" % (returncode, stderr.strip()))
        self.returncode = returncode
        self.stderr = stderr


class RacsimWarning(UserWarning):
    """racsim wrote its result but said something is off: exit 5 (some runs failed or timed out;
    they are in the result, status failed or timed_out)."""


def executable():
    """The racsim executable the commands call: $RACSIM, else <prefix>/bin/racsim beside an installed
    package (<prefix>/lib/python3/dist-packages/racsim), else racsim on PATH, else build/racsim
    of the source tree (python/racsim)."""
    if os.environ.get("RACSIM"):
        return os.environ["RACSIM"]
    here = os.path.dirname(os.path.abspath(__file__))
    installed = os.path.normpath(os.path.join(here, "..", "..", "..", "..", "bin", "racsim"))
    if os.access(installed, os.X_OK):
        return installed
    on_path = shutil.which("racsim")
    if on_path:
        return on_path
    tree = os.path.normpath(os.path.join(here, "..", "..", "build", "racsim"))
    if os.access(tree, os.X_OK):
        return tree
    raise RacsimError(127, "no racsim executable: set RACSIM=/path/to/racsim")


def _value(v):
    """A value as --set reads it (YAML): true/false, [a, b], {key: value}, floats to every digit."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join("%s: %s" % (k, _value(x)) for k, x in v.items()) + "}"
    return repr(v) if isinstance(v, float) else str(v)


def _values(v, where):
    """A grid axis: a list of values as v1,v2,... or a string as it is (lin(a,b,n), log(a,b,n))."""
    if isinstance(v, str):
        return v
    if isinstance(v, (list, tuple)) and v and all(not isinstance(x, (list, tuple, dict)) for x in v):
        return ",".join(_value(x) for x in v)
    raise TypeError("%s: a list of values or a string such as 'lin(1,10,5)', not %r" % (where, v))


# How each keyword becomes racsim's flags: a switch (True adds it), a value, or a mapping of
# scenario key paths (repeated PATH=VALUE, as --set), a grid (repeated PATH=v1,v2,...), a list
# (the flag repeated) or weights (one number or a list: 1,0.5).
SWITCH, VALUE, WEIGHTS, SETS, GRID, LIST = "switch", "value", "weights", "sets", "grid", "list"
_COMMON = {"set": SETS, "seed": VALUE, "max_steps": VALUE}
_POOL = {"jobs": VALUE, "timeout": VALUE}
_GRIDS = {"grid": GRID, "zip": GRID, "seeds": VALUE, "max_runs": VALUE}
OPTIONS = {
    "run": dict(_COMMON, no_expect=SWITCH, max_log_bytes=VALUE, seeds=VALUE, keep_runs=VALUE, resume=SWITCH,
                **_POOL),
    "sweep": dict(_COMMON, **_GRIDS, **_POOL, shard=VALUE, resume=SWITCH, keep_runs=VALUE, max_log_bytes=VALUE),
    "bound": dict(_COMMON, **_GRIDS, **_POOL, param=LIST, lo=VALUE, hi=VALUE, log=SWITCH, rtol=VALUE,
                  drift_max=VALUE, saturated_max=VALUE, probability=VALUE, max_bisections=VALUE, u_max=VALUE,
                  du_max=VALUE, u_ratio=VALUE, predict=VALUE, predict_only=SWITCH, neutral_tol=VALUE),
    "tune": dict(_COMMON, **_POOL, param=GRID, objective=VALUE, Q=WEIGHTS, R=WEIGHTS, saturated_max=VALUE,
                 drift_max=VALUE, seeds=VALUE, aggregate=VALUE, max_evals=VALUE, popsize=VALUE, sigma0=VALUE,
                 xtol=VALUE, opt_seed=VALUE, start=VALUE, write_scenario=VALUE, resume=SWITCH, max_runs=VALUE),
    "ablate": dict(_COMMON, **_POOL, objective=VALUE, Q=WEIGHTS, R=WEIGHTS, factor=VALUE, repeats=VALUE),
    "analyze": {"set": SETS, "seed": VALUE, "from_": VALUE, "to": VALUE, "period": VALUE, "neutral_tol": VALUE,
                "no_frozen": SWITCH, "differences": VALUE, "exponents": VALUE},
}
# The flags the functions set themselves, and why a caller cannot.
_TAKEN = {
    "quiet": "is always on: the function prints nothing",
    "json": "is not taken: the function returns the file racsim wrote, and what the --json summary says "
            "is in it (a run's status, seed and expect results in ds.attrs, its metrics as metrics__* variables)",
    "dry_run": "writes nothing to return: use racsim sweep --dry-run",
}
# Options whose value racsim may leave out: True gives the flag alone (--predict: lyapunov).
_IMPLICIT = {"predict"}


def _flags(command, opts):
    """racsim's arguments for the keywords `opts` of `command`; TypeError or ValueError naming the
    keyword for one the command does not take or a value of the wrong kind."""
    table = OPTIONS[command]
    args = []
    for k, v in opts.items():
        if k not in table:
            why = _TAKEN.get(k)
            raise TypeError("racsim.%s() got an unexpected keyword argument %r%s (its racsim options: %s)"
                            % (command, k, ": --%s %s" % (k.replace("_", "-"), why) if why else "",
                               ", ".join(sorted(table))))
        flag, kind = "--" + k.rstrip("_").replace("_", "-"), table[k]  # from_: --from
        if v is None:
            continue
        if kind == SWITCH:
            if not isinstance(v, bool):
                raise TypeError("racsim.%s(%s=...): True or False (the switch %s), not %r" % (command, k, flag, v))
            args += [flag] if v else []
        elif kind == VALUE:
            if v is True and k in _IMPLICIT:
                args.append(flag)
                continue
            if isinstance(v, (bool, dict, list, tuple, set)):
                raise TypeError("racsim.%s(%s=...): one value (%s VALUE), not %r" % (command, k, flag, v))
            args += [flag, _value(v)]
        elif kind == WEIGHTS:  # one number, or one per joint: 1 or [1, 0.5] as 1,0.5
            args += [flag, _values(list(v) if isinstance(v, (list, tuple)) else [v], "racsim.%s(%s=...)" % (command, k))]
        elif kind in (SETS, GRID):
            items = v.items() if isinstance(v, dict) else None
            if items is None:
                raise TypeError("racsim.%s(%s=...): a dict {key path: value%s}, not %r"
                                % (command, k, "s" if kind == GRID else "", v))
            for path, x in items:
                if not isinstance(path, str) or not path:
                    raise ValueError("racsim.%s(%s=...): a key path is a non-empty string, not %r" % (command, k, path))
                args += [flag, "%s=%s" % (path, _values(x, "racsim.%s(%s=...)[%r]" % (command, k, path))
                                          if kind == GRID else _value(x))]
        else:  # LIST
            if not isinstance(v, (str, list, tuple)):
                raise TypeError("racsim.%s(%s=...): a key path or a list of them, not %r" % (command, k, v))
            for x in [v] if isinstance(v, str) else v:
                args += [flag, _value(x)]
    return args


def _scenario_args(scenario):
    """The scenario argument and racsim's stdin: a file path as it is, a dict or a YAML text on stdin."""
    if isinstance(scenario, dict):
        import yaml
        return ["-"], yaml.safe_dump(scenario, sort_keys=False)
    if isinstance(scenario, str) and "\n" in scenario:
        return ["-"], scenario
    if scenario is None:
        return [], None
    return [os.fspath(scenario)], None


def _call(command, scenario, output, name, read, opts, ok=(0,)):
    """Runs `racsim command`, writing `output` (default: `name` in a temporary folder, removed
    afterwards), and returns read(output). Exit 5 (some runs failed or timed out: the result is
    written) warns; any other exit not in `ok` raises RacsimError."""
    args = [executable(), command]
    scen, stdin = _scenario_args(scenario)
    args += scen + _flags(command, opts)
    tmp = None
    if output is None:
        tmp = tempfile.mkdtemp(prefix="racsim-")
        target = os.path.join(tmp, name)
    else:
        target = os.fspath(output)
    try:
        p = subprocess.run(args + ["-q", "-o", target], input=stdin, capture_output=True, text=True)
        if p.returncode == 5 and os.path.exists(target):
            warnings.warn("racsim %s: %s" % (command, p.stderr.strip() or "some runs failed or timed out (exit 5)"),
                          RacsimWarning, stacklevel=3)
        elif p.returncode not in ok:
            raise RacsimError(p.returncode, p.stderr)
        try:
            return read(target)
        except FileError as e:
            if tmp is None:
                raise
            raise FileError("racsim %s's output (a temporary file, now removed)" % command, e.dataset,
                            str(e).split(": ", 1)[-1]) from None
    finally:
        if tmp:
            shutil.rmtree(tmp, ignore_errors=True)


def run(scenario=None, set=None, output=None, **opts):  # noqa: A002 (the CLI's --set)
    """Runs `scenario` and returns read_run() of the file it wrote (an xarray.Dataset); with
    seeds=N, the seed ensemble: read_ensemble() of the summary (an Ensemble of runs and points).

    scenario: a scenario file, a YAML text or a dict (given to racsim on stdin), or None for
    the embedded default. set: {key path: value} as --set PATH=VALUE (lists as [a, b]).
    output: keep the HDF5 file there (default: a temporary file, removed; with seeds, the CSV
    beside it too). Other keywords are `racsim run` options, underscores for dashes: seed=3,
    no_expect=True, max_steps=1e6, seeds=100, jobs=2, timeout=10, keep_runs="dir", resume=True;
    any other keyword is a TypeError naming it.
    A failed `expect:` (exit 3) still returns the run (ds.attrs["expect_passed"] == 0); any
    other failure raises RacsimError.
    """
    read, name = (read_ensemble, "ensemble.h5") if opts.get("seeds") else (read_run, "run.h5")
    return _call("run", scenario, output, name, read, dict(opts, set=set), ok=(0, 3))


def sweep(scenario, grid=None, zip=None, set=None, output=None, **opts):  # noqa: A002
    """Runs `racsim sweep` and returns read_sweep() of its summary (a DataFrame, one row per run);
    with seeds=N, read_ensemble() (an Ensemble: runs, and points on point x quantile x joint).

    grid, zip: {key path: values}, values a list ([5, 10, 40]) or a string ("log(1,40,12)"),
    as --grid and --zip. Other keywords: set, seed, seeds, jobs, timeout, shard ("2/8"), resume,
    keep_runs, max_steps, max_log_bytes, max_runs. output: keep SWEEP.h5 (and SWEEP.csv) there.
    Some runs failed or timed out (exit 5): the summary is returned (their status says so) with
    a RacsimWarning.
    """
    read = read_ensemble if opts.get("seeds") else read_sweep
    return _call("sweep", scenario, output, "sweep.h5", read, dict(opts, grid=grid, zip=zip, set=set))


def bound(scenario, param, lo, hi, set=None, output=None, **opts):  # noqa: A002
    """Runs `racsim bound` (the critical value of `param`, a key path or a list of key paths set to
    the same value, in [lo, hi]) and returns read_bound() of its CSV: one row per outer grid point.

    Other keywords: log=True, rtol, grid, zip (as sweep's), seeds and probability, drift_max,
    saturated_max, u_max, du_max, u_ratio, predict ("lyapunov" or "frozen"), predict_only,
    neutral_tol, max_bisections, set, seed, jobs, timeout, max_steps, max_runs. output: keep the
    CSV there.
    """
    return _call("bound", scenario, output, "bound.csv", read_bound,
                 dict(opts, param=param, lo=lo, hi=hi, set=set))


def tune(scenario, param, set=None, output=None, **opts):  # noqa: A002
    """Runs `racsim tune` and returns read_tune() of its file: a Tune(points, runs, best, attrs).

    param: {key path: "lin(a,b)" or "log(a,b)"}. Other keywords: objective ("rms_e",
    "0.5*max_abs_e + rms_e", "quadratic"), Q, R, saturated_max, drift_max, seeds, aggregate,
    max_evals, popsize, sigma0, xtol, opt_seed, start ("scenario" or "centre"), write_scenario
    (a YAML file of the best point), resume, set, seed, jobs, timeout, max_steps, max_runs.
    output: keep TUNE.h5 there.
    """
    return _call("tune", scenario, output, "tune.h5", read_tune, dict(opts, param=param, set=set))


def ablate(scenario, set=None, output=None, **opts):  # noqa: A002
    """Runs `racsim ablate` and returns read_ablation() of its table (a DataFrame, one row per
    variant). Keywords: objective, Q, R, factor, repeats (0: no timing runs), set, seed, jobs,
    timeout, max_steps. output: keep the CSV there.
    """
    return _call("ablate", scenario, output, "ablate.csv", read_ablation, dict(opts, set=set))


def analyze(scenario=None, set=None, output=None, **opts):  # noqa: A002
    """Runs `racsim analyze` (the loop's stability along its run) and returns read_analysis() of its
    file. Keywords: from_ (the window's start, s: `from` is Python's), to, period, neutral_tol,
    no_frozen, differences ("central" or "forward"), exponents, set, seed. output: keep the file.
    """
    return _call("analyze", scenario, output, "analysis.h5", read_analysis, dict(opts, set=set))
