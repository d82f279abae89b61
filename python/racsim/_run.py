"""racsim.run: one run through the racsim executable."""
import os
import shutil
import subprocess
import tempfile

from ._read import read_run


class RacsimError(RuntimeError):
    """racsim refused or failed: `returncode` is its exit code (2: bad input), `stderr` its message."""

    def __init__(self, returncode, stderr):
        super().__init__("racsim exited %d: %s" % (returncode, stderr.strip()))
        self.returncode = returncode
        self.stderr = stderr


def executable():
    """The racsim executable run() calls: $RACSIM, else <prefix>/bin/racsim beside an installed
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
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    return repr(v) if isinstance(v, float) else str(v)


def run(scenario=None, set=None, output=None, **opts):  # noqa: A002 (the CLI's --set)
    """Runs `scenario` and returns read_run() of the file it wrote, loaded into memory.

    scenario: a scenario file, a YAML text or a dict (given to racsim on stdin), or None for
    the embedded default. set: {key path: value} as --set PATH=VALUE (lists as [a, b]).
    output: keep the HDF5 file there (default: a temporary file, removed). Other keywords are
    `racsim run` options, underscores for dashes: seed=3, no_expect=True, max_steps=1e6.
    A failed `expect:` (exit 3) still returns the run (ds.attrs["expect_passed"] == 0); any
    other failure raises RacsimError.
    """
    args = [executable(), "run"]
    stdin = None
    if isinstance(scenario, dict):
        import yaml
        stdin, scenario = yaml.safe_dump(scenario, sort_keys=False), "-"
    elif isinstance(scenario, str) and "\n" in scenario:
        stdin, scenario = scenario, "-"
    if scenario is not None:
        args.append(os.fspath(scenario))
    for k, v in (set or {}).items():
        args += ["--set", "%s=%s" % (k, _value(v))]
    for k, v in opts.items():
        flag = "--" + k.replace("_", "-")
        if v is True:
            args.append(flag)
        elif v is not False and v is not None:
            args += [flag, _value(v)]
    tmp = None
    if output is None:
        tmp = tempfile.mkdtemp(prefix="racsim-")
        output = os.path.join(tmp, "run.h5")
    try:
        p = subprocess.run(args + ["-q", "-o", os.fspath(output)], input=stdin, capture_output=True, text=True)
        if p.returncode not in (0, 3):
            raise RacsimError(p.returncode, p.stderr)
        ds = read_run(output)
        return ds.load()
    finally:
        if tmp:
            shutil.rmtree(tmp, ignore_errors=True)
