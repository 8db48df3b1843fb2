"""The bond index of the default loop ('pair_loop bonded', pair_gran_bonded.h, step_indexed):
in a planar run, and in 3D on a CPU with AVX-512, it steps the intact bonds from a list made
at each neighbour build (in 3D 16 at a time in vector lanes), and hands
every other pair, and any atom with one, to the neighbour walk, in the walk's order. So its
results are the walk's bit for bit ('pair_loop walk', the same loop without the index).
The scene has what makes the index hand over: unbonded contacts (two bonded blocks pressed
together by gravity and swelling), bonds breaking in the swelling, pairs across the periodic
boundary, and on 2 ranks pairs across the rank boundary or a rank without atoms."""
import numpy as np
import pytest

import bond_scenes as sc
from slaking_tools import scene
from test_kernel_path import frames
from test_pair_loop import ATOM_COLUMNS, with_loop

NX, NY = 10, 4  # disks per row, rows per block
GAP_BETWEEN_BLOCKS = 0.02 * sc.D  # beyond bond_gap_tolerance: the blocks do not bond


def blocks_2d(steps):
    """Two hexagonal blocks of disks 0.5 um apart, each bonded across its gaps, the upper
    one 20 um above the lower, across the boundary of a box periodic in x, on a floor under
    gravity, swelling by 1 % (fix swell/shrink) so that the blocks press together and bonds
    break."""
    a = sc.D * 1.0005
    width = 1.5 * NX * a  # room to swell into
    atoms = []
    for block in range(2):
        y0 = sc.D / 2 + 1e-7 + block * (NY * a * np.sqrt(3) / 2 + GAP_BETWEEN_BLOCKS)
        for j in range(NY):
            for i in range(NX):
                # centred on the periodic boundary: pairs across it
                x = (i + 0.5 * (j % 2)) * a - NX * a / 2 + width / 2
                atoms.append((x - width if x >= width / 2 else x, y0 + j * a * np.sqrt(3) / 2))
    create = "\n".join(f"create_atoms 1 single {x!r} {y!r} 0 units box" for x, y in atoms)
    # on 2 ranks a 2 x 1 grid: each holds one side of the periodic boundary
    header = (scene.header(dimension=2, boundary="p f p") + "processors * 1 1\n"
              + scene.box((-width / 2, -0.01, -sc.D), (width / 2, 0.01, sc.D)))
    props = sc.properties(t_mu=100.0, c_mu=50.0, gamman=2e6, gammat=2e6)
    return header + create + "\n" + sc.disks_on_floor(props) + f"""fix flat all enforce2d
compute bs all bond/stats
thermo_style custom step c_bs[1] c_bs[2] c_bs[3] c_bs[4] c_bs[5] c_bs[6] ke
thermo_modify format float %.15g
thermo 100
form_bonds
run 0
fix sw all swell/shrink alpha_sw -0.01 T_sw 0.0004 alpha_sh 0.01 T_sh 0.0004 cycles 1 start 0 dwell_wet 0 dwell_dry 0
dump atoms all custom 50 atoms.dump {ATOM_COLUMNS} radius
dump_modify atoms sort id format "%d{' %.17g' * 16}"
run {steps}
"""


INDEX_LINE = "pair_loop bonded: a planar run: intact bonds are stepped through the bond index"


def unbonded_contacts(rows, width):
    """Pairs of a disk of the lower block and one of the upper (never bonded: the blocks were
    20 um apart, beyond the bonds' gap tolerance) that overlap, across the periodic x too."""
    lower, upper = rows[:NX * NY], rows[NX * NY:]
    dx = lower[:, None, 1] - upper[None, :, 1]
    dx -= width * np.round(dx / width)
    dy = lower[:, None, 2] - upper[None, :, 2]
    radsum = lower[:, None, -1] + upper[None, :, -1]
    return int(np.count_nonzero(dx * dx + dy * dy < radsum * radsum))


@pytest.mark.parametrize("nprocs,grid", [(1, "* 1 1"), (2, "* 1 1"), (2, "1 * 1")])
def test_bond_index_is_the_walk_bit_for_bit(run_liggghts, nprocs, grid):
    """Two bonded blocks swelling against each other: the dumps every 50 steps (positions,
    velocities, forces, spins, torques, radii at 17 digits) and the bond counts are the same
    with the bond index as without it, on 1 rank and on 2: split in x, pairs across the rank
    boundary; split in y, one rank without atoms. The scene has what the index hands to the
    walk: bonds breaking, and unbonded contacts."""
    script = blocks_2d(steps=2000).replace("processors * 1 1", f"processors {grid}")
    runs = {loop: run_liggghts(with_loop(script, loop), nprocs=nprocs, subdir=loop)
            for loop in ("bonded", "walk")}
    assert "pair_style gran: pair_loop walk (the bonded pair loop without its bond index)" in \
        runs["walk"].output
    assert runs["bonded"].output.count(INDEX_LINE) == 1
    assert INDEX_LINE not in runs["walk"].output
    if nprocs == 2:
        shape = "2 by 1 by 1" if grid == "* 1 1" else "1 by 2 by 1"
        assert f"{shape} MPI processor grid" in runs["bonded"].output
    a, b = ((runs[loop].workdir / "atoms.dump").read_text() for loop in ("bonded", "walk"))
    assert a.count("ITEM: TIMESTEP") == 41
    assert a == b
    ta, tb = runs["bonded"].thermo[-1], runs["walk"].thermo[-1]
    for col in ta:
        if col != "CPU":
            assert np.array_equal(ta[col], tb[col]), col
    # bonds broke in the run (after the set-up), some stayed, and the blocks touch unbonded
    broken = np.asarray(ta["bs[2]"]) + np.asarray(ta["bs[3]"])
    assert broken[0] == 0 and broken[-1] > 0
    assert ta["bs[1]"][-1] > 0
    last = frames(runs["bonded"].workdir / "atoms.dump")[2000]
    width = 1.5 * NX * sc.D * 1.0005
    assert unbonded_contacts(last, width) > 0


LANES_LINE = ("pair_loop bonded: intact bonds are stepped through the bond index, 16 at a time "
              "in AVX-512 lanes")


def cpu_has_x86_64_v4():
    """AVX-512 F, BW, CD, DQ and VL: what the 3D index's lanes need (x86-64-v4)."""
    try:
        flags = next(line for line in open("/proc/cpuinfo") if line.startswith("flags")).split()
    except (OSError, StopIteration):
        return False
    return all(f in flags for f in ("avx512f", "avx512bw", "avx512cd", "avx512dq", "avx512vl"))


@pytest.mark.parametrize("rolling,damped,nprocs", [("bond/width", False, 1), ("bond/width", False, 2),
                                                   ("off", False, 1), ("bond/width", True, 1)])
def test_3d_bond_index_in_lanes_is_the_walk_bit_for_bit(run_liggghts, rolling, damped, nprocs):
    """In 3D the index steps its bonds 16 at a time in AVX-512 lanes (bond_block_kernel.h) when
    the CPU has them, and is off otherwise. A periodic bonded packing drifting across the rank
    boundary, random velocities breaking bonds in tension and shear: the per-atom dumps and
    the per-pair forces, torques and histories every 50 steps at 17 digits, and the bond
    counts, are the same as the walk's: with and without rolling, and with viscous damping."""
    from test_pair_loop import lattice
    script = lattice(rolling, steps=300)
    if damped:
        script = script.replace("gamman peratomtypepair 1 0.0\n", "gamman peratomtypepair 1 3e4\n")
        script = script.replace("gammat peratomtypepair 1 0.0\n", "gammat peratomtypepair 1 3e4\n")
        assert "gamman peratomtypepair 1 3e4" in script and "gammat peratomtypepair 1 3e4" in script
    runs = {loop: run_liggghts(with_loop(script, loop), nprocs=nprocs, subdir=loop)
            for loop in ("bonded", "walk")}
    assert runs["bonded"].output.count(LANES_LINE) == (1 if cpu_has_x86_64_v4() else 0)
    assert LANES_LINE not in runs["walk"].output and INDEX_LINE not in runs["bonded"].output
    for name in ("atoms.dump", "pairs.dump"):
        a, b = ((runs[loop].workdir / name).read_text() for loop in ("bonded", "walk"))
        assert a.count("ITEM: TIMESTEP") == 7
        assert a == b, name
    ta, tb = runs["bonded"].thermo[-1], runs["walk"].thermo[-1]
    for col in ta:
        if col != "CPU":
            assert np.array_equal(ta[col], tb[col]), col
    # bonds broke in tension and in shear, some stayed
    assert ta["bs[2]"][-1] > 0 and ta["bs[3]"][-1] > 0 and ta["bs[1]"][-1] > 0


ROLLING_EXTRAS = {
    "rollingViscousDamping": "fix crd all property/global rollingViscousDamping peratomtypepair 1 1e-9",
    "rollingStiffnessOverride": "fix krs all property/global rollingStiffnessOverride peratomtypepair 1 1e-4",
}


WET_STRENGTHS = ("fix tw all property/global bondTensileStrengthWet peratomtypepair 1 1.0\n"
                 "fix cw all property/global bondShearStrengthWet peratomtypepair 1 0.5")


@pytest.mark.parametrize("setting", ["envelope_cutoff on", "envelope_slip on",
                                     "rollingViscousDamping", "rollingStiffnessOverride",
                                     "bondTensileStrengthWet"])
def test_3d_bond_index_is_off_where_the_lanes_do_not_step(run_liggghts, setting):
    """The lanes step the shifted envelope, dry strengths and the default rolling stiffness
    without damping only: with another envelope, rolling damping, a rolling stiffness
    override or water softening (wet strengths and fix moisture) the 3D index is not used
    (its stream would cost more than it saves), and the run is the walk's."""
    from test_pair_loop import lattice
    script = lattice(steps=100)
    if setting in ROLLING_EXTRAS:
        script = script.replace("pair_style gran", ROLLING_EXTRAS[setting] + "\npair_style gran", 1)
    elif setting == "bondTensileStrengthWet":  # water softening: wet strengths and fix moisture
        script = script.replace("pair_style gran", WET_STRENGTHS + "\npair_style gran", 1)
        # before form_bonds: its set-up pass is the first run the index would report at
        script = script.replace("form_bonds\n", "fix m all moisture D 1e-30 coordination 6\n"
                                "form_bonds\n", 1)
        assert "fix m all moisture" in script
    else:
        script = "\n".join(line + f" {setting}" if line.startswith("pair_style gran") else line
                           for line in script.splitlines()) + "\n"
    assert setting in script
    runs = {loop: run_liggghts(with_loop(script, loop), subdir=loop) for loop in ("bonded", "walk")}
    assert LANES_LINE not in runs["bonded"].output
    assert "pair_style gran: pair_loop bonded" in runs["bonded"].output
    a, b = ((runs[loop].workdir / "atoms.dump").read_text() for loop in ("bonded", "walk"))
    assert a == b
