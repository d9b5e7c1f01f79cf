"""Shared fixtures and settings of the test suite."""

from __future__ import annotations

import os

import numpy as np
import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

# the mode of this process's kernels is fixed now: compiled, unless TENDRILSIM_JIT=off runs the
# suite interpreted (in-process CLI calls never switch it; tests/test_jit.py checks the
# interpreted mode in subprocesses)
from tendrilsim import _jit

_jit.interpreting()


@pytest.fixture
def rng() -> np.random.Generator:
    """A seeded generator: every random test is reproducible."""
    return np.random.default_rng(20150301)
