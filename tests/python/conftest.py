"""Shared fixtures of the Python tests. Run through ctest (tests/CMakeLists.txt), which sets
PYTHONPATH to the build tree's package, MCNN_SOURCE_DIR and MCNN_CLI (the mcnn program)."""
import os
import pathlib

import pytest

SOURCE = pathlib.Path(os.environ.get("MCNN_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture
def source_dir():
    return SOURCE


@pytest.fixture
def arm2_short():
    """examples/arm2_IV.yaml shortened to 8 s and 2 repetitions, as a dict."""
    import yaml_free_loader
    return yaml_free_loader.arm2_short(SOURCE)
