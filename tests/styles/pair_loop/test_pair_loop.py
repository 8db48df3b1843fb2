"""The bonded pair loop in stock's arithmetic ('pair_loop bitwise', pair_gran_bonded.h,
docs/pair_loop.txt) against LIGGGHTS' own loop ('pair_loop stock'): the same scenes run by
both give bitwise the same dumps (positions,
velocities, omega, forces, torques), the same per-pair forces and histories (compute
pair/gran/local, whose pass the loops run too) and the same bond/stats counts, thermo printed
to 15 digits. Scenes: bonds forming, breaking in tension and shear, rolling and not, gap
bonds, swelling, walls, gravity, 2D and 3D, 1 and 2 ranks, and a restart resumed by the
other loop. The default loop, 'pair_loop bonded', which steps intact bonds on the bond
kernels, is compared with the bitwise loop in test_kernel_path.py."""
import os

import numpy as np
import pytest

import bond_scenes as sc
from slaking_tools.layout import history_names

LOOPS = ("bitwise", "stock")
ATOM_COLUMNS = "id x y z vx vy vz fx fy fz omegax omegay omegaz tqx tqy tqz"


def dumps(every, rolling=True):
    """Per-atom state and per-pair forces, torques and history, every `every` steps."""
    nhist = len(history_names()) - (0 if rolling else 3)
    ncols = 9 + nhist  # id (3), force (3), torque (3), history
    cols = " ".join(f"c_pl[{k}]" for k in range(1, ncols + 1))
    return (f"dump atoms all custom {every} atoms.dump {ATOM_COLUMNS}\n"
            f"dump_modify atoms sort id format \"%d{' %.17g' * 15}\"\n"
            "compute pl all pair/gran/local id force torque history\n"
            f"dump pairs all local {every} pairs.dump {cols}\n"
            f"dump_modify pairs format \"{' '.join(['%.17g'] * ncols)}\"\n")


def with_loop(script, loop):
    """Appends 'pair_loop <loop>' to every bonded pair_style line of the script."""
    lines = [line + f" pair_loop {loop}" if line.startswith("pair_style gran") and
             "bond/linear" in line else line for line in script.splitlines()]
    assert any("pair_loop" in line for line in lines)
    return "\n".join(lines) + "\n"


def run_both(run_liggghts, script, nprocs=1, files=None):
    runs = {loop: run_liggghts(with_loop(script, loop), nprocs=nprocs, subdir=loop, files=files)
            for loop in LOOPS}
    for loop, run in runs.items():
        assert f"pair_style gran: pair_loop {loop}" in run.output
    return runs


def assert_bitwise_same(runs, names=("atoms.dump", "pairs.dump")):
    a, b = (runs[loop] for loop in LOOPS)
    for name in names:
        text_a, text_b = (a.workdir / name).read_text(), (b.workdir / name).read_text()
        assert text_a.count("ITEM: TIMESTEP") >= 2, name
        assert text_a == text_b, f"{name} differs between the loops"
    thermo_a, thermo_b = a.thermo[-1], b.thermo[-1]
    assert thermo_a.keys() == thermo_b.keys()
    for col in thermo_a:
        if col != "CPU":
            assert np.array_equal(thermo_a[col], thermo_b[col]), col
    return thermo_a


def lattice(rolling="bond/width", **kw):
    """bond_scenes.lattice_script with the dumps (a periodic 3D packing, bonded, drifting
    across the rank boundary, random velocities breaking bonds in tension and shear)."""
    script = sc.lattice_script(thermal=1.0, **kw)
    if rolling != "bond/width":
        script = script.replace("rolling_friction bond/width", f"rolling_friction {rolling}")
    return script.replace("thermo 50\n", "thermo 50\n" + dumps(50, rolling == "bond/width"))


@pytest.mark.parametrize("rolling,nprocs", [("bond/width", 1), ("off", 1), ("bond/width", 2)])
def test_lattice_breaking_is_bitwise_stock(run_liggghts, rolling, nprocs):
    runs = run_both(run_liggghts, lattice(rolling), nprocs=nprocs)
    end = assert_bitwise_same(runs)
    if nprocs == 2:
        assert "2 by 1 by 1 MPI processor grid" in runs["bitwise"].output
        assert end["crossed"][-1] >= 24  # atoms migrated between the ranks
    # bonds broke in tension and in shear, some stayed
    assert end["bs[2]"][-1] > 0 and end["bs[3]"][-1] > 0 and end["bs[1]"][-1] > 0


def test_limit_force_takes_the_models_path_for_intact_bonds(run_liggghts):
    """The lean path of intact bonds has no clamp of the normal force: with the normal model's
    'limitForce on' the loop runs them through the models, bitwise stock. The clamp acts on
    this scene (normal damping 3e7 1/s: separating contacts' kn*overlap - gamman*vn < 0): the
    run differs from the one without it."""
    damped = lattice().replace("gamman peratomtypepair 1 0.0\n", "gamman peratomtypepair 1 3e7\n")
    assert damped != lattice()

    def limited(script):
        return "\n".join(line + " limitForce on" if line.startswith("pair_style gran") and
                         "bond/linear" in line else line for line in script.splitlines()) + "\n"
    runs = run_both(run_liggghts, limited(damped))
    assert_bitwise_same(runs)
    free = run_liggghts(with_loop(damped, "bitwise"), subdir="free")
    assert (free.workdir / "atoms.dump").read_text() != \
        (runs["bitwise"].workdir / "atoms.dump").read_text()


@pytest.mark.parametrize("writer,reader", [("stock", "bitwise"), ("bitwise", "stock")])
def test_restart_resumed_by_the_other_loop(run_liggghts, writer, reader):
    """The first half run by one loop writes the restart (the pair style is re-read from it,
    on the default loop, then re-defined); the second half by each loop is bitwise the same."""
    first = run_liggghts(with_loop(lattice(restart_at=150, steps=150), writer), subdir="first")
    assert f"pair_loop {writer}" in first.output
    restart = (first.workdir / "state.restart").read_bytes()
    resumed = {}
    for loop in LOOPS:
        folder = first.workdir.parent / loop
        folder.mkdir()
        (folder / "state.restart").write_bytes(restart)
        resumed[loop] = run_liggghts(with_loop(lattice(steps=150, read_restart="state.restart"),
                                               loop), subdir=loop)
        # read_restart builds the default loop, the pair_style line then the chosen one
        assert "pair_style gran: pair_loop bonded" in resumed[loop].output
    end = assert_bitwise_same(resumed)
    assert end["Step"][0] == 150 and end["Step"][-1] == 300
    assert end["bs[2]"][-1] + end["bs[3]"][-1] > 0


def gap_pair(settings, velocity, steps):
    """Atom 2 moved by fix move away from or across atom 1; bonds formed at a gap."""
    script = sc.pair_script(sc.D + 2e-6, steps, velocity=velocity,
                            settings="bond_gap_tolerance 5e-6 " + settings)
    return script.replace("run ", dumps(1) + "run ", 1)


@pytest.mark.parametrize("velocity,broken", [((0.05, 0.0, 0.0), "bs[2]"),
                                             ((-0.02, 0.3, 0.1), "bs[3]")])
def test_gap_bond_breaking_is_bitwise_stock(run_liggghts, velocity, broken):
    """A bond formed across a 2 um gap (surfacesClose) and pulled apart (tension break) or
    sheared while closing the gap (shear break, still at a gap); shear breaks in contact are
    the lattice's and the 2D block's."""
    runs = run_both(run_liggghts, gap_pair("", velocity, 300))
    end = assert_bitwise_same(runs)
    assert runs["bitwise"].output.count("1 of them across a gap") == 1
    assert end[broken][-1] == 1 and end["bs[1]"][-1] == 0


def disks_2d(steps=600):
    """A 2D hexagonal block of disks 0.5 um apart, bonded across the gaps, swelling by
    fix swell/shrink on a floor (fix wall/gran, the bonded law's wall variant) under gravity,
    the bottom row frozen (fix freeze: meff of its pairs), the pressure's virial (its tally):
    bonds form at gaps, come into contact, and the swelling breaks some."""
    a = sc.D * 1.0005
    nx, ny = 8, 6
    atoms = []
    for j in range(ny):
        for i in range(nx):
            atoms.append(((i + 0.5 * (j % 2)) * a - 4 * a, j * a * np.sqrt(3) / 2 + sc.D / 2 + 1e-7))
    create = "\n".join(f"create_atoms 1 single {x!r} {y!r} 0 units box" for x, y in atoms)
    props = sc.properties(t_mu=20.0, c_mu=10.0, gamman=0.05, gammat=0.05)
    return sc.header(dimension=2, box=0.01) + create + "\n" + sc.disks_on_floor(props) + f"""group bottom id 1:{nx}
fix pinned bottom freeze
fix sw all swell/shrink alpha_sw -0.1 T_sw 0.0002 alpha_sh 0.1 T_sh 0.0002 cycles 1 start 0 dwell_wet 0 dwell_dry 0
fix flat all enforce2d
compute virial all pressure thermo_temp virial
form_bonds
compute bs all bond/stats
thermo_style custom step c_bs[1] c_bs[2] c_bs[3] c_bs[4] c_bs[5] c_bs[6] ke c_virial
thermo_modify format float %.15g
thermo 100
{dumps(100)}run {steps}
"""


@pytest.mark.parametrize("nprocs", [1, 2])
def test_2d_swelling_on_a_wall_is_bitwise_stock(run_liggghts, nprocs):
    runs = run_both(run_liggghts, disks_2d(), nprocs=nprocs)
    end = assert_bitwise_same(runs)
    assert "117 bonds formed (117 of them across a gap)" in runs["bitwise"].output
    assert end["bs[6]"][-1] > 0
    assert end["bs[2]"][-1] + end["bs[3]"][-1] > 0


def test_bad_pair_loop_value_names_keyword_value_and_choices(run_liggghts):
    script = with_loop(lattice(steps=10), "fast")
    run = run_liggghts(script, check=False)
    assert run.returncode != 0
    assert ("pair_loop = 'fast', but it must be 'bonded' (the default), 'walk' (the bonded loop "
            "without its bond index), 'bitwise' (the bonded loop in stock's arithmetic) or 'stock' "
            "(LIGGGHTS' own loop)" in run.output)
    missing = script.replace("pair_loop fast", "pair_loop")
    run = run_liggghts(missing, subdir="missing", check=False)
    assert run.returncode != 0
    assert ("keyword 'pair_loop' needs a value: 'bonded' (the default), 'walk', 'bitwise' or "
            "'stock'" in run.output)


def test_default_is_the_bonded_loop_and_stock_is_liggghts_own(run_liggghts):
    """Without the keyword the bonded loop runs. What it leaves out stops it: the summed
    normal force of LIGGGHTS' loop (a property/atom named sum_normal_force_) is filled by the
    stock loop only (Fn of the one contact each step), the bonded loop refuses to run without it."""
    script = sc.pair_script(sc.D * 0.999, 2, bond=False)
    assert "pair_loop" not in script
    plain = run_liggghts(script, subdir="default")
    assert "pair_style gran: pair_loop bonded (the bonded pair loop)" in plain.output
    summed = ("fix sum_normal_force_ all property/atom sum_normal_force_ scalar no no no 0.\n"
              "variable s1 equal f_sum_normal_force_[1]\n")
    script = script.replace("timestep", summed + "timestep", 1).replace(
        "thermo_style custom step", "thermo_style custom step v_s1")
    stock = run_liggghts(with_loop(script, "stock"), subdir="stock").thermo[-1]
    # each step adds the contact's Fn = kn * overlap (1 um, at rest, no damping)
    assert stock["s1"][-1] > 0
    assert np.diff(stock["s1"]) == pytest.approx(sc.KN * 1e-6, rel=1e-9)
    for loop in ("bonded", "bitwise"):
        refused = run_liggghts(with_loop(script, loop), subdir=loop, check=False)
        assert refused.returncode != 0
        assert (f"pair_loop {loop}: the summed normal force (sum_normal_force_) is not "
                "supported by this loop; add 'pair_loop stock' to the pair_style") in refused.output


REFERENCE = os.environ.get("SLAKING_REFERENCE_LIGGGHTS")


@pytest.mark.skipif(not REFERENCE, reason="set SLAKING_REFERENCE_LIGGGHTS to a build from "
                    "before the bonded loop (it has no pair_loop keyword) to compare with it")
@pytest.mark.parametrize("scene", ["lattice", "disks_2d"])
def test_bitwise_loop_is_bitwise_a_build_without_it(run_liggghts, scene):
    """Optional, with two binaries: the scene on 'pair_loop bitwise' and on the reference
    build (its only loop, stock's) gives the same dumps bitwise."""
    script = lattice() if scene == "lattice" else disks_2d()
    runs = {"bitwise": run_liggghts(with_loop(script, "bitwise"), subdir="bitwise"),
            "stock": run_liggghts(script, subdir="stock", binary=REFERENCE)}
    assert "pair_loop bitwise" in runs["bitwise"].output
    assert "pair_loop" not in runs["stock"].output
    assert_bitwise_same(runs)
