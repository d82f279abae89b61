"""The version of the package pip installs: the racsim source tree's, by the rules of its top
CMakeLists.txt (racsim/_version.py), written into the installed package as _build_version.py.
Everything else is in pyproject.toml."""
import os
import runpy

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))
_v = runpy.run_path(os.path.join(HERE, "racsim", "_version.py"))  # not an import: no h5py needed to build
ROOT = _v["source_root"](os.path.join(HERE, "racsim"))
if ROOT is None:
    raise SystemExit("%s: not the python/ folder of a racsim source tree (its version is the tree's)" % HERE)
VERSION = _v["of_source_tree"](ROOT)


class BuildPy(build_py):
    def run(self):
        super().run()
        with open(os.path.join(self.build_lib, "racsim", "_build_version.py"), "w", encoding="utf-8") as f:
            f.write('"""Written by setup.py when the package was built."""\nversion = %r\n' % VERSION)


setup(version=VERSION, cmdclass={"build_py": BuildPy})
