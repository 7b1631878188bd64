"""Shared fixtures of the Python tests: a small world split by episode, models trained
on it once (small networks, few epochs: the tests check the bridge, not the fit), and
the hpn tool of the same build (HPN_TOOL, set by ctest)."""
import os
import pathlib
import sys

import pytest

import hpn

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def world():
    data = hpn.generate("arm7", seed=2, operators=3, tasks=2, episodes=4, steps=30)
    train, test, _ = data.split(by="episode", test_fraction=0.25, seed=0)
    return train, test


@pytest.fixture(scope="session")
def trained(world):
    train, _ = world
    f = hpn.train_dynamics(train, hidden=[32, 32], epochs=8, seed=1, quiet=True)
    g = hpn.train_habit(train, hidden=[16], epochs=8, seed=1, quiet=True)
    pooled = hpn.train_habit(train, pooled=True, hidden=[16], epochs=8, seed=1, quiet=True)
    return f, g, pooled


@pytest.fixture(scope="session")
def tool():
    path = os.environ.get("HPN_TOOL")
    if not path:
        pytest.skip("HPN_TOOL is not set (ctest sets it to the hpn tool of this build)")
    return path


@pytest.fixture(scope="session")
def report_problems():
    """problems(report_path) -> the schema problems of a report (tests/validate_reports.py)."""
    sys.path.insert(0, str(SOURCE_DIR / "tests"))
    import validate_reports
    schema_dir = SOURCE_DIR / "docs" / "schemas"
    schemas = validate_reports.load_schemas(schema_dir)
    return lambda path: validate_reports.problems_of(path, schema_dir, schemas)
