"""Shared by the tests of the mesopart Python package (run by ctest as python.<file>)."""
import os

import pytest

SOURCE_DIR = os.environ.get("MESOPART_SOURCE_DIR",
                            os.path.join(os.path.dirname(__file__), "..", ".."))


@pytest.fixture
def example():
    """The path of examples/<name>."""
    return lambda name: os.path.join(SOURCE_DIR, "examples", name)
