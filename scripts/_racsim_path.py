"""Puts the racsim Python package on sys.path for the scripts beside this file: an installed
package (Debian's python3 path, PYTHONPATH) wins; else the source tree's python/ (scripts/ ->
../python) or an installed prefix's lib/python3/dist-packages (share/racsim/scripts ->
../../../lib/python3/dist-packages). `import _racsim_path` before `import racsim`."""
import importlib.util
import os
import sys

if importlib.util.find_spec("racsim") is None:
    _here = os.path.dirname(os.path.abspath(__file__))
    for _p in (os.path.join(_here, "..", "python"),
               os.path.join(_here, "..", "..", "..", "lib", "python3", "dist-packages")):
        if os.path.isfile(os.path.join(_p, "racsim", "__init__.py")):
            sys.path.insert(0, os.path.normpath(_p))
            break
