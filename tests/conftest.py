"""Fixtures and options shared by every test."""

from __future__ import annotations

import numpy as np
import pytest


def pytest_addoption(parser):  # type: ignore[no-untyped-def]
    parser.addoption("--regenerate", action="store_true",
                     help="Rewrite golden files (README examples, reports) from current output.")


@pytest.fixture
def regenerate(request) -> bool:  # type: ignore[no-untyped-def]
    """Whether to rewrite golden files instead of comparing with them."""
    return bool(request.config.getoption("--regenerate"))


@pytest.fixture
def rng() -> np.random.Generator:
    """A seeded generator: every random state in the tests is reproducible."""
    return np.random.default_rng(20261212)


@pytest.fixture(autouse=True)
def elsewhere(tmp_path, monkeypatch):  # type: ignore[no-untyped-def]
    """Each test runs in its own empty folder: nothing it (or MuJoCo's log) writes lands
    in the source tree, and no pyproject.toml of the checkout configures check."""
    monkeypatch.chdir(tmp_path)
