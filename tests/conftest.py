"""Shared fixtures: the binaries and a runner bound to a fresh temp folder."""
import subprocess
import sys
from pathlib import Path

import pytest

# the repository root (slaking_tools) comes from pytest.ini's pythonpath; tests/ itself for
# the scene helpers (bond_scenes) that tests/stability uses too
sys.path.insert(0, str(Path(__file__).resolve().parent))
from slaking_tools import harness  # noqa: E402


def pytest_configure(config):
    config.addinivalue_line("markers", "long: a long run, not part of the default test command")
    config.addinivalue_line("markers", "stock: needs Debian's stock /usr/bin/liggghts")


@pytest.fixture(scope="session")
def liggghts_bin():
    if not harness.OUR_BINARY.exists():
        pytest.fail(f"{harness.OUR_BINARY} is missing: build it with scripts/build.sh")
    return harness.OUR_BINARY


@pytest.fixture(scope="session")
def stock_bin():
    if not harness.STOCK_BINARY.exists():
        pytest.fail(f"{harness.STOCK_BINARY} is missing: scripts/install-deps.sh installs it")
    return harness.STOCK_BINARY


@pytest.fixture
def run_liggghts(tmp_path, liggghts_bin):
    """run_liggghts(script, nprocs=1, subdir='run', **kw) -> harness.Run in a temp folder."""
    def _run(script, nprocs=1, subdir="run", **kw):
        kw.setdefault("binary", liggghts_bin)
        return harness.run(script, tmp_path / subdir, nprocs=nprocs, **kw)
    return _run


@pytest.fixture(scope="session")
def specimen_10mm(tmp_path_factory, liggghts_bin):
    """The specimen of input-scripts/specimen at 10 x 10 mm (2D, seed 1), made once; tests
    copy it, never change it."""
    spec = tmp_path_factory.mktemp("spec")
    subprocess.run([sys.executable, str(harness.REPO / "input-scripts" / "specimen" / "prepare_specimen.py"),
                    "rect2d", "--width", "0.01", "--height", "0.01", "--workdir", str(spec),
                    "--liggghts", str(liggghts_bin)], check=True, capture_output=True)
    return spec / "specimen.data"
