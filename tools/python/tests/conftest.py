"""Shared paths for the Python suite: the repository (COALESCE_ROOT) and the
`coalesce` executable (COALESCE_EXE), both set by CTest; the defaults fit a
build in build/ run from the repository root."""
import os
import pathlib

import pytest

ROOT = pathlib.Path(os.environ.get("COALESCE_ROOT", pathlib.Path(__file__).resolve().parents[3]))
EXE = os.environ.get("COALESCE_EXE", str(ROOT / "build" / "tools" / "coalesce"))


@pytest.fixture(autouse=True)
def _at_root(monkeypatch):
    # Scenario files name their worlds relative to the repository, as the
    # command is run from there.
    monkeypatch.chdir(ROOT)
