"""The bond index of the default loop ('pair_loop bonded', pair_gran_bonded.h, step_indexed):
in a planar run it steps the intact bonds from a list made at each neighbour build, and hands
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


def test_bond_index_is_left_out_in_3d(run_liggghts):
    """In 3D the index does not pay (bench/README.md, session 20: it loses 4-8 % on the full
    core after its failure), and it is not used."""
    from test_pair_loop import lattice
    run = run_liggghts(lattice(steps=20))
    assert "pair_style gran: pair_loop bonded" in run.output
    assert INDEX_LINE not in run.output
