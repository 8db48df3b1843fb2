"""Our build against Debian's stock LIGGGHTS, serial against MPI, and bad build input."""
import subprocess

import numpy as np
import pytest

from slaking_tools import harness
from slaking_tools.paths import REPO

SCENE = (REPO / "tests" / "scenes" / "in.stock_packing").read_text()

# Same source, same model: only compiler flags differ (-O3 here, Debian's -O2), so the
# runs must agree to round-off. Measured: bitwise equal over 12000 steps.
STOCK_KE_RTOL = 1e-10
# 2 ranks sum ghost contributions in another order; measured: bitwise equal too.
MPI_KE_RTOL = 1e-8


@pytest.mark.stock
def test_stock_scene_matches_debian_binary(tmp_path, liggghts_bin, stock_bin):
    ours = harness.run(SCENE, tmp_path / "ours", binary=liggghts_bin).last_thermo()
    stock = harness.run(SCENE, tmp_path / "stock", binary=stock_bin).last_thermo()
    np.testing.assert_array_equal(ours["Step"], stock["Step"])
    np.testing.assert_array_equal(ours["Atoms"], stock["Atoms"])
    assert ours["KinEng"][-1] > 0
    # Kinetic energy falls by 3 orders of magnitude while the packing settles: compare
    # every sampled step, not just the end.
    np.testing.assert_allclose(ours["KinEng"], stock["KinEng"], rtol=STOCK_KE_RTOL, atol=0)


def test_two_ranks_match_serial(tmp_path, liggghts_bin):
    serial = harness.run(SCENE, tmp_path / "serial", binary=liggghts_bin).last_thermo()
    mpi = harness.run(SCENE, tmp_path / "mpi", nprocs=2, binary=liggghts_bin)
    assert "on 2 procs" in mpi.output
    mpi = mpi.last_thermo()
    assert mpi["Atoms"][-1] == serial["Atoms"][-1] == 2000
    np.testing.assert_allclose(mpi["KinEng"], serial["KinEng"], rtol=MPI_KE_RTOL, atol=0)


def _configure(tmp_path, *options):
    """Runs cmake's configure step; returns (exit code, its output with line wraps undone)."""
    result = subprocess.run(
        ["cmake", "-S", str(harness.REPO), "-B", str(tmp_path / "build"),
         "-DSLAKING_UNIT_TESTS=OFF", *options],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=300)
    return result.returncode, " ".join(result.stdout.split())


def test_wrong_source_dir_fails_configure_with_advice(tmp_path):
    code, output = _configure(tmp_path, f"-DLIGGGHTS_SOURCE_DIR={tmp_path / 'not-liggghts'}")
    assert code != 0
    assert "is not a LIGGGHTS-PUBLIC checkout" in output
    assert "Point it at the top folder of a LIGGGHTS-PUBLIC" in output


def test_tarball_with_wrong_checksum_fails_configure_with_advice(tmp_path):
    fake = tmp_path / "liggghts_3.8.0+repack1.orig.tar.xz"
    fake.write_bytes(b"not the upstream release")
    code, output = _configure(tmp_path, f"-DLIGGGHTS_TARBALL={fake}")
    assert code != 0
    assert "c18721d9a870c5170f03b91e4f1ffe13335c66ed1f0ff2c64ebd3be91c37867a" in output
    assert "delete it and configure again" in output


def _liggghts_flags(tmp_path, *options):
    code, output = _configure(tmp_path, *options)
    assert code == 0, output
    flags = (tmp_path / "build" / "CMakeFiles" / "liggghts.dir" / "flags.make").read_text()
    return next(line for line in flags.splitlines() if line.startswith("CXX_FLAGS")).split()


def test_native_option_adds_march_native_without_fused_multiply_adds(tmp_path):
    """-DSLAKING_NATIVE=ON compiles for this CPU but keeps a*b + c rounded twice, so the
    results stay bit for bit those of the portable build (bench/README.md: 3D bond 0.66 of
    stock plain against 0.77; with fused multiply-adds 0.56, but then rounded otherwise)."""
    native = _liggghts_flags(tmp_path / "native", "-DSLAKING_NATIVE=ON")
    assert "-march=native" in native and "-ffp-contract=off" in native
    portable = _liggghts_flags(tmp_path / "portable")
    assert "-march=native" not in portable and "-ffp-contract=off" not in portable
