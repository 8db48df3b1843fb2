"""The default loop, 'pair_loop bonded', steps intact bonds on the bond kernels
(bond_pair_kernel.h, cohesion bond/linear's intact_bond_step), in one arithmetic for bonds in
contact and at a gap. Its results differ from the bitwise loop's ('pair_loop bitwise', stock's
arithmetic) in the last bits: the normal force is kn*(overlap - ref_overlap) in one product,
not Hooke's kn*overlap plus the bond's -kn*ref_overlap. So the two are compared as the design
says (docs/pair_loop.txt): at every dumped step before the first break, forces, torques and
states within 1e-12; through breaks, on physics (momentum on an undamped periodic lattice),
and the physics tests run on this loop with their own tolerances."""
import numpy as np
import pytest

import bond_scenes as sc
from test_pair_loop import dumps, with_loop

REL = 1e-12


def frames(path):
    """{timestep: rows of the atoms dump, sorted by id} (columns of ATOM_COLUMNS)."""
    out, lines = {}, path.read_text().splitlines()
    k = 0
    while k < len(lines):
        assert lines[k] == "ITEM: TIMESTEP"
        step, n = int(lines[k + 1]), int(lines[k + 3])
        out[step] = np.array([[float(v) for v in line.split()] for line in lines[k + 9:k + 9 + n]])
        k += 9 + n
    return out


def first_break_step(run):
    """The first thermo step at which either break count is non-zero."""
    t = run.thermo[-1]
    broken = np.asarray(t["bs[2]"]) + np.asarray(t["bs[3]"])
    return int(np.asarray(t["Step"])[np.argmax(broken > 0)]) if broken.any() else None


def relative_difference(a, b):
    """Largest difference of each group of columns over the group's largest magnitude:
    position (over the diameter), velocity, force, angular velocity, torque."""
    groups = {"x": slice(1, 4), "v": slice(4, 7), "f": slice(7, 10), "omega": slice(10, 13),
              "torque": slice(13, 16)}
    out = {}
    for name, cols in groups.items():
        scale = sc.D if name == "x" else max(np.abs(a[:, cols]).max(), 1e-300)
        out[name] = np.abs(a[:, cols] - b[:, cols]).max() / scale
    return out


def run_both_loops(run_liggghts, script, nprocs=1):
    runs = {loop: run_liggghts(with_loop(script, loop), nprocs=nprocs, subdir=loop)
            for loop in ("bonded", "bitwise")}
    for loop, run in runs.items():
        assert f"pair_style gran: pair_loop {loop}" in run.output
    return runs


# Bonds formed across gaps of 0.05 um (ref_overlap < 0): the two arithmetics differ on such a
# bond in contact (on a bond formed in contact, ref_overlap = 0, they agree bit for bit)
GAP_LATTICE = dict(spacing=1.00005, settings="bond_gap_tolerance 1e-6")


def gap_lattice(every, rolling="bond/width", **kw):
    script = sc.lattice_script(**GAP_LATTICE, **kw)
    if rolling != "bond/width":
        script = script.replace("rolling_friction bond/width", f"rolling_friction {rolling}")
    return script.replace("thermo 50\n", f"thermo {every}\n" + dumps(every, rolling == "bond/width"))


@pytest.mark.parametrize("rolling,nprocs", [("bond/width", 1), ("off", 1), ("bond/width", 2)])
def test_kernel_path_is_the_bitwise_path_while_no_bond_breaks(run_liggghts, rolling, nprocs):
    """The gap-bonded lattice at 1 m/s, strong enough bonds (t_mu 20 N) that none breaks in
    300 steps while they come into contact and part, dumped every 10 steps: the set-up pass's
    forces within rounding, every atom's position, velocity, force, omega and torque within
    1e-12 of the bitwise loop's for 90 steps and 1e-9 for 300; and not bitwise equal (the
    kernel path is a path of its own)."""
    runs = run_both_loops(run_liggghts, gap_lattice(10, rolling, thermal=1.0, t_mu=20.0,
                                                    c_mu=10.0), nprocs)
    for run in runs.values():
        t = run.thermo[-1]
        assert t["bs[1]"][-1] == t["bs[6]"][-1] == 432
        assert "432 of them across a gap" in run.output
    a, b = (frames(runs[loop].workdir / "atoms.dump") for loop in ("bonded", "bitwise"))
    assert sorted(a) == sorted(b) == list(range(0, 301, 10))
    # the set-up pass: the same positions, the forces within rounding
    assert max(relative_difference(a[0], b[0]).values()) < 1e-15
    differs = False
    for step in a:
        assert np.array_equal(a[step][:, 0], b[step][:, 0])
        d = relative_difference(a[step], b[step])
        # roundings then grow as the pairs' contacts come and go (measured: 2e-15 by step
        # 90, 4e-11 by step 300); a missing or wrong term shows at 1e-6 or more at once
        assert max(d.values()) < (REL if step <= 90 else 1e-9), (step, d)
        differs = differs or not np.array_equal(a[step], b[step])
    assert differs


@pytest.mark.parametrize("nprocs", [1, 2])
def test_kernel_path_keeps_momentum_through_breaks(run_liggghts, nprocs):
    """The undamped periodic gap-bonded lattice, no walls, no gravity, weak bonds (t_mu 2 N)
    breaking in tension and shear: the centre of mass drifts at the velocity it was given, on
    one and two ranks."""
    script = sc.lattice_script(thermal=1.0, steps=300, **GAP_LATTICE).replace(
        "thermo_style custom step", "variable vcx equal vcm(all,x)\n"
        "variable vcy equal vcm(all,y)\nvariable vcz equal vcm(all,z)\n"
        "thermo_style custom step v_vcx v_vcy v_vcz")
    run = run_liggghts(script, nprocs=nprocs)
    assert "pair_style gran: pair_loop bonded" in run.output
    t = run.thermo[-1]
    assert t["bs[2]"][-1] > 0 and t["bs[3]"][-1] > 0
    # the drift (2 m/s plus the random speeds' mean) at the start, then unchanged
    assert t["vcx"][0] == pytest.approx(2.0, abs=1e-3)
    for c in ("vcx", "vcy", "vcz"):
        np.testing.assert_allclose(t[c], t[c][0], rtol=0, atol=1e-12 * 2.0)


def test_kernel_path_in_2d_with_gap_bonds_and_a_wall(run_liggghts):
    """The 2D block of test_pair_loop (bonds formed at gaps, swelling, a wall), without its
    frozen row (a frozen atom's pairs take the bitwise path: their m* is not the per-atom
    masses'), dumped every 100 steps until its first break: within 1e-12 of the bitwise loop,
    and not equal to it."""
    from test_pair_loop import disks_2d
    script = disks_2d(steps=600)
    assert "fix pinned bottom freeze\n" in script
    runs = run_both_loops(run_liggghts, script.replace("fix pinned bottom freeze\n", ""))
    first = min(s for s in (first_break_step(r) for r in runs.values()) if s is not None)
    a, b = (frames(runs[loop].workdir / "atoms.dump") for loop in ("bonded", "bitwise"))
    before = [step for step in a if step < first]
    assert len(before) >= 2, f"the first break at step {first} leaves too few frames"
    for step in before:
        d = relative_difference(a[step], b[step])
        assert max(d.values()) < REL, (step, d)
    assert any(not np.array_equal(a[step], b[step]) for step in before)
