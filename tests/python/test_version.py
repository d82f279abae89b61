"""racsim.__version__ follows the top CMakeLists.txt's rules (the version `racsim --version` prints):
each rule on a describe string, and on clones of this tree with a tag, configured by CMake itself
(lib/generated/version.cpp holds what the C++ build gets)."""
import os
import re
import subprocess

import pytest

import racsim
from racsim import _version as v
from conftest import SOURCE


@pytest.mark.parametrize("tagged, untagged, expected", [
    ("v1.2.3-0-g0123abc", None, "1.2.3"),  # on the tag
    ("v1.2.3-0-g0123abc-dirty", None, "1.2.3+0.g0123abc.dirty"),  # on the tag, modified
    ("v1.2.3-4-g0123abc", None, "1.2.3+4.g0123abc"),
    ("v1.2.3-4-g0123abc-dirty", None, "1.2.3+4.g0123abc.dirty"),
    (None, "0123abc", "0.1.0+0123abc"),  # no tag: the project's VERSION and the commit
    (None, "0123abc-dirty", "0.1.0+0123abc-dirty"),
    ("release-7", "0123abc", "0.1.0+0123abc"),  # not a vX.Y.Z tag
    (None, None, "0.1.0+unknown"),  # no git
])
def test_rules(tagged, untagged, expected):
    assert v.from_describe(tagged, untagged, "0.1.0") == expected


def git(cwd, *args):
    subprocess.run(["git", *args], cwd=cwd, check=True, capture_output=True)


def cmake_version(src, build):
    """The version CMake gives the C++ build of `src` (configured without tests or benchmarks)."""
    p = subprocess.run(["cmake", "-S", src, "-B", build, "-DRACSIM_BUILD_TESTS=OFF", "-DRACSIM_BUILD_BENCH=OFF"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    with open(os.path.join(build, "lib", "generated", "version.cpp")) as f:
        return re.search(r'return "([^"]*)";', f.read()).group(1)


def test_clones_as_cmake_configures_them(tmp_path):
    """A clone with no tag, then tagged v9.8.7, then a commit after the tag, then modified: at each
    step the package's version is the one CMake configures, and the four differ."""
    clone = str(tmp_path / "src")
    git(str(tmp_path), "clone", "-q", "--shared", SOURCE, clone)  # tags made here stay in the clone
    git(clone, "config", "user.email", "test@example.org")
    git(clone, "config", "user.name", "test")
    tags = subprocess.run(["git", "tag"], cwd=clone, capture_output=True, text=True, check=True).stdout.split()
    if tags:
        git(clone, "tag", "-d", *tags)

    def append_line():
        with open(os.path.join(clone, "README.md"), "a") as f:
            f.write("\n")

    steps = [("untagged", lambda: None), ("tagged", lambda: git(clone, "tag", "v9.8.7")),
             ("after the tag", lambda: git(clone, "commit", "-q", "--allow-empty", "-m", "after the tag")),
             ("modified", append_line)]
    seen = []
    for i, (state, step) in enumerate(steps):
        step()
        expected = cmake_version(clone, str(tmp_path / ("build%d" % i)))
        assert v.of_source_tree(clone) == expected, state
        seen.append(expected)
    assert seen[1] == "9.8.7" and len(set(seen)) == 4, seen


def test_package_version_in_a_source_tree():
    assert racsim.__version__ == v.of_source_tree(v.source_root())


def test_a_tree_without_git_as_cmake_configures_it(tmp_path, monkeypatch):
    """A tarball of the tree (git archive: no .git): <project VERSION>+unknown, as CMake says."""
    monkeypatch.setenv("GIT_CEILING_DIRECTORIES", str(tmp_path))  # git looks no higher (for both)
    tree = tmp_path / "tree"
    tree.mkdir()
    archive = subprocess.run(["git", "archive", "HEAD"], cwd=SOURCE, capture_output=True, check=True).stdout
    subprocess.run(["tar", "-x", "-C", str(tree)], input=archive, check=True)
    expected = cmake_version(str(tree), str(tmp_path / "build"))
    assert v.of_source_tree(str(tree)) == expected and expected.endswith("+unknown")
    assert v.source_root(str(tree / "python" / "racsim")) == str(tree)
