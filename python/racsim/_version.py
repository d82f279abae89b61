"""racsim's version, by the rules of the top CMakeLists.txt (what `racsim --version` prints).

The C++ build takes it from `git describe` when it is configured: X.Y.Z on a commit tagged vX.Y.Z,
X.Y.Z+<commits since>.g<hash>[.dirty] after it, and without a tag <project VERSION>+<git describe
--always --dirty>. The package's version is the same string:

- installed with pip: fixed when it was installed (setup.py writes _build_version.py from the
  source tree's git describe, the rules below);
- imported from a source tree (PYTHONPATH=python): that tree's git describe, now (the rules below);
- otherwise (installed by `cmake --install`, no git): the version of the racsim executable it runs.

This file is also run by setup.py on its own (no package import: h5py is not needed to build).
"""
import os
import re
import subprocess

_TAGGED = re.compile(r"^v([0-9]+\.[0-9]+\.[0-9]+)-([0-9]+)-(g[0-9a-f]+)(-dirty)?$")
_PROJECT = re.compile(r"project\s*\(\s*racsim\s+VERSION\s+([0-9]+\.[0-9]+\.[0-9]+)")


def from_describe(tagged, untagged, project_version):
    """The version CMake derives from `git describe --tags --match "v[0-9]*" --long --dirty`
    (`tagged`, None when it failed), `git describe --always --dirty` (`untagged`, None when it
    failed) and project(racsim VERSION ...)."""
    m = _TAGGED.match(tagged or "")
    if m:
        version = m.group(1)
        if m.group(2) != "0" or m.group(4):
            version += "+%s.%s%s" % (m.group(2), m.group(3), (m.group(4) or "").replace("-", "."))
        return version
    return "%s+%s" % (project_version, untagged or "unknown")


def _git(root, *args):
    try:
        p = subprocess.run(["git", *args], cwd=root, capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.SubprocessError):
        return None
    return p.stdout.strip() if p.returncode == 0 and p.stdout.strip() else None


def source_root(here=None):
    """The racsim source tree this package sits in (its python/racsim), or None. Without git (a
    tarball) its version is CMake's too: <project VERSION>+unknown."""
    here = here or os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "..", ".."))
    try:
        project_version(root)
    except (OSError, RuntimeError):
        return None
    return root


def project_version(root):
    with open(os.path.join(root, "CMakeLists.txt"), encoding="utf-8") as f:
        m = _PROJECT.search(f.read())
    if not m:
        raise RuntimeError("%s/CMakeLists.txt: no project(racsim VERSION X.Y.Z)" % root)
    return m.group(1)


def of_source_tree(root):
    """The version the C++ build of source tree `root` gets when configured now."""
    tagged = _git(root, "describe", "--tags", "--match", "v[0-9]*", "--long", "--dirty")
    untagged = None if _TAGGED.match(tagged or "") else _git(root, "describe", "--always", "--dirty")
    return from_describe(tagged, untagged, project_version(root))


def of_executable(path):
    """The version `path --version` prints ("racsim 0.1.0+59d7e9a")."""
    p = subprocess.run([path, "--version"], capture_output=True, text=True, timeout=60)
    words = p.stdout.split()
    if p.returncode != 0 or len(words) != 2 or words[0] != "racsim":
        raise RuntimeError("%s --version: exit %d, printed %r" % (path, p.returncode, p.stdout))
    return words[1]
