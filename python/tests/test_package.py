"""The package surface: version, docstrings on everything public, and .pyi stubs that describe
exactly what the runtime offers."""

from __future__ import annotations

import ast
import inspect
import re
from pathlib import Path

import fitconnect
from fitconnect import _core

PACKAGE_DIR = Path(fitconnect.__file__).parent
SOURCE_ROOT = Path(__file__).resolve().parents[2]


def public_attributes(cls):
    return {name for name in vars(cls) if not name.startswith("_")}


def stub_tree(name):
    return ast.parse((PACKAGE_DIR / name).read_text(), filename=name)


def stub_class_members(tree, cls_name):
    for node in tree.body:
        if isinstance(node, ast.ClassDef) and node.name == cls_name:
            return {
                n.name if isinstance(n, ast.FunctionDef) else n.targets[0].id
                for n in node.body
                if isinstance(n, (ast.FunctionDef, ast.Assign))
            }
    raise AssertionError(f"class {cls_name} missing from the stub")


def stub_top_level_names(tree):
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            names.add(node.target.id)
        elif isinstance(node, ast.ImportFrom) and node.level > 0:  # re-exports, not typing helpers
            names.update(alias.asname or alias.name for alias in node.names)
    return names


def test_version_is_the_project_version():
    project = re.search(r"project\(fitconnect VERSION (\S+)", (SOURCE_ROOT / "CMakeLists.txt").read_text())
    assert fitconnect.__version__ == project.group(1)
    assert re.fullmatch(r"\d+\.\d+\.\d+", fitconnect.__version__)


def test_everything_public_has_a_docstring():
    assert fitconnect.__doc__ and len(fitconnect.__doc__) > 200
    for name in fitconnect.__all__:
        obj = getattr(fitconnect, name)
        if callable(obj):
            assert inspect.getdoc(obj), name
    for cls in (fitconnect.Result, fitconnect.Curve, fitconnect.Sampling, fitconnect.Truth):
        for name in public_attributes(cls):
            assert inspect.getdoc(getattr(cls, name)), f"{cls.__name__}.{name}"
    for member in fitconnect.SampleClass:
        assert member.__doc__


def test_stubs_match_the_runtime_classes():
    core = stub_tree("_core.pyi")
    for cls in (_core.Result, _core.Curve, _core.Sampling, _core.Truth):
        stubbed = stub_class_members(core, cls.__name__)
        runtime = public_attributes(cls) | ({"__len__"} if hasattr(cls, "__len__") else set())
        assert stubbed == runtime, cls.__name__
    core_names = {n for n in dir(_core) if not n.startswith("_")} | {"__version__"}
    assert stub_top_level_names(core) == core_names


def test_package_stub_covers_all_exports():
    package = stub_tree("__init__.pyi")
    assert set(fitconnect.__all__) <= stub_top_level_names(package)
    assert stub_class_members(package, "SampleClass") == {k.name for k in fitconnect.SampleClass}
    assert (PACKAGE_DIR / "py.typed").is_file()


def test_reconstruct_signature_is_keyword_only_after_points():
    sig = inspect.signature(fitconnect.reconstruct)
    assert list(sig.parameters) == [
        "points",
        "method",
        "denoise",
        "max_work",
        "max_passes",
        "ref_open_ends",
        "ref_outliers",
        "ref_end_fits",
        "ref_purges",
        "ref_blend",
        "schedule",
        "threads",
        "progress",
    ]
    assert sig.parameters["method"].kind is inspect.Parameter.KEYWORD_ONLY
    assert sig.parameters["max_work"].kind is inspect.Parameter.KEYWORD_ONLY
    assert sig.parameters["method"].default == "fitconnect"
    assert sig.parameters["denoise"].default is True
    assert sig.parameters["max_work"].default == 0
    assert sig.parameters["schedule"].default == "tiled" == fitconnect.SCHEDULES[0]


def test_readme_gives_reconstructs_signature():
    # README.md's Python section quotes the call with every keyword and its default; it has to
    # be the runtime's, or a reader tries options that do not exist (or misses ones that do).
    readme = (SOURCE_ROOT / "README.md").read_text()
    quoted = re.search(r"`fitconnect\.reconstruct\(points, \*, ([^`]*)\)`", readme)
    assert quoted, "README.md no longer quotes fitconnect.reconstruct(points, *, ...)"
    documented = {}
    for item in quoted.group(1).split(", "):
        name, default = item.split("=")
        documented[name] = ast.literal_eval(default)
    sig = inspect.signature(fitconnect.reconstruct)
    actual = {n: p.default for n, p in sig.parameters.items() if n != "points"}
    assert documented == actual


def test_ref_purges_reaches_the_core_and_is_checked():
    # A noise-free T (a bar and a stem meeting its middle, splitmix64 positions as in
    # tests/shapes.h): sparing clean curves keeps most samples on curves; REF's purges
    # (ref_purges=True) eat the T from its ends where the ends grow as REF's do
    # (ref_open_ends=True; clean ends are bounded otherwise and stop short of the junction).
    mask = (1 << 64) - 1
    state = 1

    def next01():
        nonlocal state
        state = (state + 0x9E3779B97F4A7C15) & mask
        z = state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & mask
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & mask
        return ((z ^ (z >> 31)) >> 11) * 2.0**-53

    import numpy as np
    import pytest

    rows = []
    for i in range(1800):
        rows.append((0.0, next01()) if i % 3 == 2 else (2.0 * next01() - 1.0, 0.0))
    points = np.array(rows)
    kept = sum(len(c.indices) for c in fitconnect.reconstruct(points).curves)
    ref = fitconnect.reconstruct(points, ref_purges=True, ref_open_ends=True)
    kept_ref = sum(len(c.indices) for c in ref.curves)
    assert kept >= 1300 and kept_ref <= 900, (kept, kept_ref)
    with pytest.raises(TypeError, match="ref_purges must be a bool"):
        fitconnect.reconstruct(points, ref_purges=1)
