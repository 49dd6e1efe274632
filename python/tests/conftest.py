"""Shared fixtures and shape generators of the fitconnect Python tests.

The shapes are those of tests/shapes.h ("#P by 2" arrays built in code, noise-free so no RNG is
involved). A run in which no test passed is turned into a failure: every test skipping (or none
being collected, pytest's exit code 5) must never look like success under ctest.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

import fitconnect

_passed = 0


def pytest_runtest_logreport(report):
    global _passed
    if report.when == "call" and report.passed:
        _passed += 1


def pytest_sessionfinish(session, exitstatus):
    if exitstatus == 0 and _passed == 0:
        session.exitstatus = 1
        print("\nfitconnect tests: no test passed (all skipped?) - treated as a failure")


def circle(n, r=1.0, c=(0.0, 0.0), phase=0.0):
    """n samples of a circle at equal angles starting at `phase`, shape (n, 2)."""
    t = phase + 2 * np.pi * np.arange(n) / n
    return np.c_[c[0] + r * np.cos(t), c[1] + r * np.sin(t)]


def ellipse(n, a, b, c=(0.0, 0.0)):
    """n samples of an axis-aligned ellipse with semi-axes a, b at equal parameter steps."""
    t = 2 * np.pi * np.arange(n) / n
    return np.c_[c[0] + a * np.cos(t), c[1] + b * np.sin(t)]


def arc(n, r, t0, t1, c=(0.0, 0.0)):
    """n samples of a circular arc from angle t0 to t1, both ends included."""
    t = t0 + (t1 - t0) * np.arange(n) / (n - 1)
    return np.c_[c[0] + r * np.cos(t), c[1] + r * np.sin(t)]


@functools.lru_cache(maxsize=None)
def fitconnect_available():
    """True once the FitConnect method is implemented in the C++ core."""
    try:
        fitconnect.reconstruct(circle(64), method="fitconnect")
    except ValueError as error:
        if "not implemented" in str(error):
            return False
        raise
    return True


@pytest.fixture(params=["hnn-crust", "fitconnect"])
def method(request):
    """Each method; fitconnect is skipped (with a reason) while the core does not offer it."""
    if request.param == "fitconnect" and not fitconnect_available():
        pytest.skip("method fitconnect is not implemented in the C++ core yet")
    return request.param
