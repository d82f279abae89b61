"""`pip install ./python` into a venv over Debian's packages (issue 21): offline, as docs/python.md
says, then the installed package (not the source tree's) imports, has the source tree's version,
and runs racsim. Its own ctest (python_pip_install_in_venv): it builds the package in-tree
(python/build, python/racsim.egg-info; both git-ignored)."""
import os
import subprocess
import sys

import pytest

SOURCE = os.environ.get("RACSIM_SOURCE", os.path.join(os.path.dirname(__file__), "..", "..", ".."))
RACSIM = os.environ.get("RACSIM", "")


def test_pip_install_in_a_venv(tmp_path):
    if not RACSIM:
        pytest.fail("RACSIM (the racsim executable) is not set: run this test through ctest")
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    py = str(venv / "bin" / "python")
    env = {k: x for k, x in os.environ.items() if k != "PYTHONPATH"}  # not the source tree's package
    p = subprocess.run([py, "-m", "pip", "install", "--no-build-isolation", "--no-index", "./python"],
                       cwd=SOURCE, capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stdout + p.stderr
    check = r"""
import importlib.metadata, os, sys
import racsim
assert racsim.__file__.startswith(sys.prefix), racsim.__file__  # the venv's copy
print(racsim.__version__)
print(importlib.metadata.version("racsim"))
ds = racsim.run(set={"duration": 0.1})
assert ds.attrs["status"] == "completed" and "error__e" in ds
"""
    p = subprocess.run([py, "-c", check], cwd=str(tmp_path), capture_output=True, text=True,
                       env=dict(env, RACSIM=RACSIM))
    assert p.returncode == 0, p.stderr
    version, metadata = p.stdout.split()
    sys.path.insert(0, os.path.join(SOURCE, "python"))
    from racsim import _version as v
    assert version == v.of_source_tree(SOURCE)  # what CMake configures from this tree (test_version.py)
    assert metadata == version.replace("-", ".")  # PEP 440's normal form of the same version
