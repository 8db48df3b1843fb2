"""Stock mesh walls after patch 0015 (fix contacthistory/mesh gives no page slots to an atom
with no mesh element in reach): the contacts, forces and histories are stock's. 48 spheres
fall, bounce and slide on a floor of eight triangles between four plane walls, so that
atoms come into the floor's reach, leave it when they bounce, and cross the triangles'
edges (seconds).

Known answers: Debian's stock binary gives the same trajectories (to round-off, as
test_build_foundation.py asserts it); no sphere is lost, and they come to rest on the floor,
each a radius less its weight's overlap m g / kn up.
"""
import numpy as np
import pytest

from slaking_tools import scene, stl
from slaking_tools.readers import read_dump_tables

D, RHO, KN, G = 0.002, 2600.0, 2000.0, 9.81  # m, kg/m3, N/m, m/s2


def floor_stl(path):
    """A 20 x 20 mm floor at z = 0 of 2 x 2 squares (eight triangles)."""
    triangles = []
    for ix in range(2):
        for iy in range(2):
            triangles += stl.rectangle((0.01 * ix, 0.01 * iy, 0.0), (0.01, 0, 0), (0, 0.01, 0))
    stl.write_ascii_stl(path, triangles, name="floor")


def fall_script(steps=30000, every=200):
    return scene.header(boundary="f f f") + scene.box((0, 0, -0.005), (0.02, 0.02, 0.04)) + f"""\
lattice         sc 0.004
region          fill block 0.0035 0.0165 0.0035 0.0165 0.002 0.013 units box
create_atoms    1 region fill
set             group all diameter {D} density {RHO}
# pseudo-random velocities, a function of the atom ID only: sliding and bouncing
variable        vx atom 0.02*sin(12.9898*id)
variable        vy atom 0.02*sin(78.2330*id)
variable        vz atom 0.3*sin(37.7190*id)
velocity        all set v_vx v_vy v_vz
neighbor        0.0005 bin
neigh_modify    delay 0
{scene.contact_properties(KN, 1500.0, 5000.0, 5000.0, 0.5)}pair_style      gran model hooke/stiffness tangential history
pair_coeff      * *
fix             floor all mesh/surface file floor.stl type 1
fix             walls all wall/gran model hooke/stiffness tangential history mesh n_meshes 1 meshes floor
fix             xlo all wall/gran model hooke/stiffness tangential history primitive type 1 xplane 0.0
fix             xhi all wall/gran model hooke/stiffness tangential history primitive type 1 xplane 0.02
fix             ylo all wall/gran model hooke/stiffness tangential history primitive type 1 yplane 0.0
fix             yhi all wall/gran model hooke/stiffness tangential history primitive type 1 yplane 0.02
fix             grav all gravity {G} vector 0 0 -1
fix             integr all nve/sphere
timestep        1e-5
dump            state all custom {every} dump.fall id x y z vx vy vz fx fy fz omegax omegay omegaz
dump_modify     state sort id format "%d{' %.17g' * 12}"
thermo_style    custom step atoms ke
thermo_modify   format float %.17g
thermo          {every}
run             {steps}
"""


@pytest.fixture
def fall_runner(run_liggghts, tmp_path):
    """fall_runner(binary=None, subdir='run') -> (harness.Run, frames) of the fall."""
    def _run(binary=None, subdir="run"):
        (tmp_path / subdir).mkdir(parents=True, exist_ok=True)
        floor_stl(tmp_path / subdir / "floor.stl")
        kw = {"binary": binary} if binary else {}
        result = run_liggghts(fall_script(), subdir=subdir, **kw)
        return result, read_dump_tables(result.workdir / "dump.fall")
    return _run


def test_spheres_come_to_rest_on_the_mesh_floor(fall_runner):
    result, frames = fall_runner()
    assert result.last_thermo()["Atoms"][-1] == 48
    z = {step: rows[:, 3] for step, rows in frames.items()}
    # the scene has what the patch is about: atoms out of the floor's reach, then in it,
    # and atoms that leave it again after touching it
    r = 0.5 * D
    assert np.sum(z[0] > r + 0.004) >= 16
    near = {step: zs < r + 0.0005 for step, zs in z.items()}
    came_and_left = np.zeros(48, bool)
    steps = sorted(z)
    for a, b in zip(steps, steps[1:]):
        came_and_left |= near[a] & ~near[b]
    assert came_and_left.sum() >= 1
    # at the end they rest on the floor in one layer, each a radius less its weight's
    # overlap m g / kn (5e-8 m) up; a few lean on a neighbour
    sag = RHO * np.pi * D**3 / 6 * G / KN
    assert np.sum(np.abs(z[steps[-1]] - (r - sag)) < 1e-6 * sag) >= 40


@pytest.mark.stock
def test_mesh_walls_match_debian_binary(fall_runner, stock_bin):
    """The same fall on Debian's stock binary (same source, other compiler flags, no
    patch 0015): measured bitwise equal; asserted to round-off as test_build_foundation does."""
    ours, a = fall_runner(subdir="ours")
    stock, b = fall_runner(binary=stock_bin, subdir="stock")
    assert sorted(a) == sorted(b)
    for step in a:
        np.testing.assert_allclose(a[step], b[step], rtol=1e-10, atol=1e-300)
    np.testing.assert_allclose(ours.last_thermo()["KinEng"], stock.last_thermo()["KinEng"],
                               rtol=1e-10, atol=0)
