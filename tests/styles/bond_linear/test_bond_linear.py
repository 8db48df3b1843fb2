"""Known-answer tests of cohesion bond/linear (linear contact bond) on single pairs and a
small packing: tension and shear breaks on all three envelopes, gap bonds, no re-bonding,
energy, MPI and restart identity, equality with stock LIGGGHTS when unbonded, bad input."""
import numpy as np
import pytest

import bond_scenes as sc
from bond_scenes import D, KN, KT, MU
from slaking_tools.layout import history_column, history_names
from slaking_tools.paths import REPO

T_MU, C_MU = 100.0, 50.0
PULL = 0.01    # m/s: 1e-9 m and 0.1 N of normal force per 1e-7 s step
SHEAR = 0.01   # m/s: 0.025 N of shear force per step


def rows(run, block=-1):
    b = run.thermo[block]
    fn, ft, r = sc.normal_and_shear(b)
    return b, fn, ft, r


# ----------------------------------------------------------------------------- tension

@pytest.mark.parametrize("settings", ["", "envelope_slip on"])
def test_tension_break_at_t_mu(run_liggghts, settings):
    run = run_liggghts(sc.pair_script(D, 1200, velocity=(PULL, 0, 0), settings=settings))
    assert "form_bonds: 1 bonds formed" in run.output
    b, fn, ft, r = rows(run)
    intact = b["bs[1]"] == 1
    assert intact[0] and not intact[-1]
    delta = D - r
    # before the break: Fn = kn*delta, also at a gap (tension)
    assert np.allclose(fn[intact], KN * delta[intact], rtol=0, atol=1e-6 * T_MU)
    assert (delta[intact] < 0).sum() > 900
    max_tension = -fn[intact].min()
    assert abs(max_tension - T_MU) <= 0.01 * T_MU
    # after it: no force at all, counted as a tensile break
    assert np.all(fn[~intact] == 0) and np.all(ft[~intact] == 0)
    assert b["bs[2]"][-1] == 1 and b["bs[3]"][-1] == 0 and b["bs[6]"][-1] == 1


def test_envelope_is_tested_on_the_elastic_force(run_liggghts):
    """With strong normal damping (about 10 N at the pulling speed) the bond still breaks
    when the elastic force kn*delta reaches -t_mu, not the total force."""
    meff = 0.5 * sc.RHO * np.pi / 6 * D**3
    gamman = 10.0 / (meff * PULL)
    script = sc.pair_script(D, 1200, velocity=(PULL, 0, 0)).replace(
        "gamman peratomtypepair 1 0.0", f"gamman peratomtypepair 1 {gamman!r}")
    b, fn, ft, r = rows(run_liggghts(script))
    intact = b["bs[1]"] == 1
    damping = fn[intact][5:] - KN * (D - r[intact][5:])
    assert np.allclose(damping, -10.0, rtol=1e-3)  # the damping really acts
    last = np.nonzero(intact)[0][-1]
    assert abs(KN * (D - r[last]) + T_MU) <= 0.01 * T_MU
    assert abs(KN * (D - r[last + 1]) + T_MU) <= 0.01 * T_MU
    assert -fn[last] > 1.05 * T_MU  # the total force went past t_mu before the break


def test_gap_bond_is_stress_free_at_formation(run_liggghts):
    gap = 5e-7
    run = run_liggghts(sc.pair_script(D + gap, 1200, velocity=(PULL, 0, 0),
                                      settings="bond_gap_tolerance 1e-6"))
    assert "form_bonds: 1 bonds formed (1 of them across a gap)" in run.output
    b, fn, ft, r = rows(run)
    intact = b["bs[1]"] == 1
    # the reference is the gap at formation: zero force there, kn*(delta + gap) later
    assert abs(fn[0]) < 1e-6
    assert np.allclose(fn[intact], KN * (D - r[intact] + gap), atol=1e-6 * T_MU)
    assert abs(-fn[intact].min() - T_MU) <= 0.01 * T_MU
    assert not intact[-1]


def test_no_bond_beyond_gap_tolerance(run_liggghts):
    run = run_liggghts(sc.pair_script(D + 5e-7, 10, settings="bond_gap_tolerance 4e-7"))
    assert "form_bonds: 0 bonds formed" in run.output
    run = run_liggghts(sc.pair_script(D + 5e-7, 10), subdir="default")
    assert "form_bonds: 0 bonds formed" in run.output


# ------------------------------------------------------------------------------- shear

def shear_limit(envelope, fn):
    if envelope == "cutoff":
        return C_MU + MU * fn
    if envelope == "slip":
        return C_MU + MU * max(fn, 0.0)
    return C_MU + MU * (fn + T_MU)


ENVELOPE_SETTINGS = {"shifted": "", "cutoff": "envelope_cutoff on", "slip": "envelope_slip on"}


def sheared_pair(fn_target, envelope, extra_steps=300, post=""):
    """Bond at contact, pull to the normal force fn_target if it is a tension (bonds form
    stress-free), then shear at constant speed at that fixed normal distance."""
    separation = D - max(fn_target, 0.0) / KN
    pull_steps = int(round(-min(fn_target, 0.0) / (KN * PULL * 1e-7)))
    steps = int(shear_limit(envelope, fn_target) / (KT * SHEAR * 1e-7)) + extra_steps
    shear = f"unfix mv\nfix shear a2 move linear 0 {SHEAR} 0\nrun {steps}\n"
    return sc.pair_script(separation, pull_steps, velocity=(PULL, 0, 0),
                          settings=ENVELOPE_SETTINGS[envelope], post=shear + post)


@pytest.mark.parametrize("envelope", ["shifted", "cutoff"])
@pytest.mark.parametrize("fn_target", [40.0, 10.0, -40.0])
def test_shear_break_on_envelope(run_liggghts, envelope, fn_target):
    run = run_liggghts(sheared_pair(fn_target, envelope))
    b, fn, ft, r = rows(run)
    intact = b["bs[1]"] == 1
    assert intact[0] and not intact[-1]
    last = np.nonzero(intact)[0][-1]
    limit = shear_limit(envelope, fn[last])
    # the last intact state lies on the envelope (within one step of loading)
    assert ft[last] <= limit * (1 + 1e-9)
    assert limit - ft[last] <= 0.01 * limit
    assert b["bs[3]"][-1] == 1 and b["bs[2]"][-1] == 0
    after = slice(last + 2, None)
    if fn_target > 0:
        # a frictional contact now: it slides at mu*Fn, Fn unchanged
        assert np.allclose(ft[after], MU * fn[after], rtol=1e-6)
        assert np.allclose(fn[after], KN * (D - r[after]), rtol=1e-9)
    else:
        assert np.all(fn[after] == 0) and np.all(ft[after] == 0)


@pytest.mark.parametrize("fn_target", [40.0, -40.0])
def test_slip_envelope_slides_bonded_then_breaks_in_tension(run_liggghts, fn_target):
    pull_steps = int((T_MU + fn_target) / (KN * PULL * 1e-7)) + 300
    post = f"unfix shear\nfix pull a2 move linear {PULL} 0 0\nrun {pull_steps}\n"
    run = run_liggghts(sheared_pair(fn_target, "slip", extra_steps=1000, post=post))
    b, fn, ft, r = rows(run, block=-2)
    assert np.all(b["bs[1]"] == 1)  # sliding does not break it
    assert np.allclose(ft[-500:], [shear_limit("slip", f) for f in fn[-500:]], rtol=1e-6)
    b, fn, ft, r = rows(run, block=-1)
    intact = b["bs[1]"] == 1
    assert not intact[-1]
    assert abs(-fn[intact].min() - T_MU) <= 0.01 * T_MU
    assert b["bs[2]"][-1] == 1 and b["bs[3]"][-1] == 0


def test_no_rebonding_after_break(run_liggghts):
    post = ("unfix mv\nfix back a2 move linear -0.01 0 0\nrun 1500\n"
            "unfix back\nfix again a2 move linear 0.01 0 0\nrun 1500\n")
    run = run_liggghts(sc.pair_script(D, 1200, velocity=(PULL, 0, 0), post=post))
    for block in (-2, -1):
        b, fn, ft, r = rows(run, block)
        assert np.all(b["bs[1]"] == 0)
        delta = D - r
        # an unbonded contact: kn*delta in overlap, nothing at a gap, never tension
        assert fn.min() >= 0.0
        assert np.allclose(fn, np.where(delta > 0, KN * delta, 0.0), atol=1e-9)
        assert (delta > 0).any() and (delta < 0).any()
    assert run.thermo[-1]["bs[6]"][-1] == 1 and run.thermo[-1]["bs[2]"][-1] == 1


# ------------------------------------------------------------------------------ energy

def free_pair_script(v_rel, steps, dt=1e-9, thermo=7):
    return sc.header() + f"""create_atoms 1 single 0 0 0 units box
create_atoms 1 single {D} 0 0 units box
set atom * diameter {D} density {sc.RHO}
neighbor 2e-4 bin
neigh_modify delay 0
{sc.properties()}{sc.pair_style()}timestep {dt}
group a1 id 1
group a2 id 2
fix integr all nve/sphere
form_bonds
velocity a1 set {-v_rel / 2} 0 0
velocity a2 set {v_rel / 2} 0 0
compute bs all bond/stats
variable delta equal {D}-(x[2]-x[1])
variable epot equal 0.5*{KN}*v_delta*v_delta*(c_bs[1]>0)
variable etot equal ke+v_epot
thermo_style custom step ke v_epot v_etot v_delta c_bs[1]
thermo_modify format float %.15g
thermo {thermo}
run {steps}
"""


def test_bonded_oscillation_conserves_energy(run_liggghts):
    run = run_liggghts(free_pair_script(4.0, 100000))
    b = run.last_thermo()
    assert np.all(b["bs[1]"] == 1)
    # it really swings through overlap and gap (tension carried by the bond)
    assert b["delta"].min() < -2e-7 and b["delta"].max() > 2e-7
    e = b["etot"]
    assert np.max(np.abs(e - e[0])) / e[0] < 1e-4


def test_bonded_pair_with_shear_and_rolling_conserves_energy(run_liggghts):
    """A free bonded pair with relative transverse velocities and a spin: the normal, shear
    and rolling springs all swing. Kinetic + rotational + spring energies (the springs read
    from the contact history through compute pair/gran/local) stay constant within 1e-4
    over 1e5 steps: the bond's forces and torques derive from its stored energy."""
    k_roll = KN * (0.1 * D) ** 2 / 16
    script = sc.header() + f"""create_atoms 1 single 0 0 0 units box
create_atoms 1 single {D} 0 0 units box
set atom * diameter {D} density {sc.RHO}
neighbor 2e-4 bin
neigh_modify delay 0
{sc.properties()}{sc.pair_style()}timestep 1e-9
group a1 id 1
group a2 id 2
compute pl all pair/gran/local history
form_bonds
velocity a1 set -1 0.5 0
velocity a2 set 1 -0.5 0.3
# spin sphere 1 up (628 rad/s about (0,1,1)) in place for one step, then let go
fix spin a1 move rotate 0 0 0 0 1 1 0.01
run 1
unfix spin
fix integr all nve/sphere
compute bs all bond/stats
compute hs all reduce sum {' '.join(f'c_pl[{history_column(n, 1)}]' for n in ('shearx', 'sheary', 'shearz', 'rolling_moment_x', 'rolling_moment_y', 'rolling_moment_z'))}
variable es equal 0.5*{KT}*(c_hs[1]^2+c_hs[2]^2+c_hs[3]^2)
variable er equal 0.5*(c_hs[4]^2+c_hs[5]^2+c_hs[6]^2)/{k_roll!r}
variable delta equal {D}-sqrt((x[2]-x[1])^2+(y[2]-y[1])^2+(z[2]-z[1])^2)
variable en equal 0.5*{KN}*v_delta^2
compute rot all erotate/sphere
variable etot equal ke+c_rot+v_en+v_es+v_er
thermo_style custom step ke c_rot v_en v_es v_er v_etot c_bs[1]
thermo_modify format float %.15g
thermo 997
run 100000
"""
    b = run_liggghts(script).last_thermo()
    assert np.all(b["bs[1]"] == 1)
    e = b["etot"]
    # every spring carries energy at some point
    assert b["es"].max() > 0.05 * e[0] and b["er"].max() > 1e-3 * e[0]
    assert b["en"].max() > 0.2 * e[0]
    assert np.max(np.abs(e - e[0])) / e[0] < 1e-4


def test_breaking_bond_releases_no_more_than_it_stored(run_liggghts):
    run = run_liggghts(free_pair_script(20.0, 3000, thermo=1))
    b = run.last_thermo()
    assert b["bs[1]"][-1] == 0
    ke0, ke_end = b["KinEng"][0], b["KinEng"][-1]
    stored_at_break = 0.5 * T_MU**2 / KN
    assert ke_end <= ke0 * (1 + 1e-9)
    assert ke_end >= ke0 - stored_at_break * 1.01


# ----------------------------------------------------------------- MPI and restarts

def step_row(run, step):
    b = run.thermo[-1]
    k = int(np.nonzero(b["Step"] == step)[0][0])
    return {name: col[k] for name, col in b.items()}


def assert_same_state(a, b):
    for col in ("bs[1]", "bs[2]", "bs[3]", "bs[6]"):
        assert a[col] == b[col], col
    for col in ("fsum", "KinEng"):
        assert abs(a[col] - b[col]) <= 1e-9 * abs(a[col]), col


def test_serial_two_ranks_and_restart_agree(run_liggghts):
    """A bonded periodic packing with a drift along x: rows of atoms sit 1e-6 m below the
    rank boundary x = Lx/2 and cross it after ~50 steps (migration at the rebuilds every 10
    steps); random velocities break about a quarter of the bonds."""
    serial = run_liggghts(sc.lattice_script(thermal=1.0), subdir="serial")
    two = run_liggghts(sc.lattice_script(thermal=1.0), nprocs=2, subdir="mpi")
    assert "2 by 1 by 1 MPI processor grid" in two.output
    first = run_liggghts(sc.lattice_script(thermal=1.0, restart_at=150), subdir="restart")
    second = run_liggghts(sc.lattice_script(thermal=1.0, steps=150, read_restart="state.restart"),
                          subdir="restart")
    end_serial = step_row(serial, 300)
    # the row of 24 atoms 1e-6 m below x = Lx/2 has drifted into the other rank
    assert step_row(serial, 0)["crossed"] == 0
    assert step_row(two, 300)["crossed"] >= 24
    assert end_serial["bs[6]"] == 432
    assert 0 < end_serial["bs[2]"] + end_serial["bs[3]"] < 432
    assert (end_serial["bs[1]"] + end_serial["bs[2]"] + end_serial["bs[3]"]
            == end_serial["bs[6]"])
    for step in (50, 150, 250, 300):
        assert_same_state(step_row(serial, step), step_row(two, step))
    for step in (200, 300):
        assert_same_state(step_row(serial, step), step_row(second, step))
    assert_same_state(step_row(first, 150), step_row(second, 150))


def test_per_bond_local_output(run_liggghts):
    """compute pair/gran/local ... history gives per-bond rows a dump local writes: with
    'pos id force history' the history starts at column 13 (bond state first), and the
    bond's elastic Fn is where slaking_layout says."""
    ncols = 12 + len(history_names())
    cols = " ".join(f"c_pl[{k}]" for k in range(1, ncols + 1))
    script = sc.lattice_script(thermal=1.0, steps=100).replace(
        "thermo 50", "thermo 50\ncompute pl all pair/gran/local pos id force history\n"
        f"dump bonds all local 100 bonds.dump {cols}\n"
        f"dump_modify bonds format \"{' '.join(['%.15g'] * ncols)}\"")
    run = run_liggghts(script)
    text = (run.workdir / "bonds.dump").read_text().split("ITEM: ENTRIES")[-1].splitlines()[1:]
    rows = np.array([[float(v) for v in line.split()] for line in text if line.strip()])
    state, fn_bond = rows[:, 12], rows[:, history_column('bond_normal_force', 13) - 1]
    end = step_row(run, 100)
    assert (state == 1).sum() == end["bs[1]"]
    assert set(np.unique(state)) <= {0.0, 1.0, 2.0, 3.0}
    # the bond's elastic normal force is the normal part of the pair force
    xi, xj, f = rows[:, 0:3], rows[:, 3:6], rows[:, 9:12]
    d = xi - xj
    box = 6 * 0.9999 * D
    d[:, :2] -= box * np.round(d[:, :2] / box)
    d[:, 2] -= 4 * 0.9999 * D * np.round(d[:, 2] / (4 * 0.9999 * D))
    en = d / np.linalg.norm(d, axis=1)[:, None]
    intact = state == 1
    assert np.allclose((f * en).sum(axis=1)[intact], fn_bond[intact], rtol=1e-9, atol=1e-9)


def test_long_run_bond_count_serial_vs_two_ranks(run_liggghts):
    """Chaos lets serial and parallel runs drift apart over a long run: the bond count must
    still agree within 2 % of the bonds formed."""
    script = sc.lattice_script(thermal=1.0, steps=3000)
    serial = run_liggghts(script, subdir="serial")
    two = run_liggghts(script, nprocs=2, subdir="mpi")
    a, b = step_row(serial, 3000), step_row(two, 3000)
    assert abs(a["bs[1]"] - b["bs[1]"]) <= 0.02 * a["bs[6]"]
    for r in (a, b):
        assert r["bs[1]"] + r["bs[2]"] + r["bs[3]"] == r["bs[6]"]


# ------------------------------------------------------------- unbonded == stock model

def settling_script(cohesion, rolling="off", cdf=1.01, steps=2000):
    """27 spheres in a lattice that overlaps by 5e-7 m (50 N) each other and a primitive
    floor, with random velocities: they push apart, slide and spin. Nothing is bonded."""
    a = 0.9995 * D
    return sc.header(boundary="p p f") + f"""lattice sc {a} origin 0.5 0.5 {(0.5 * D - 5e-7) / a}
region lat block 0 {3 * a} 0 {3 * a} 0 {3 * a} units box
create_atoms 1 region lat
set atom * diameter {D} density {sc.RHO}
neighbor 2e-4 bin
neigh_modify delay 0 contact_distance_factor {cdf}
{sc.properties(gamman=2e3, gammat=1e3)}{sc.pair_style(cohesion, rolling)}timestep 1e-8
fix gravi all gravity 9.81 vector 0.0 0.3 -1.0
fix floor all wall/gran model hooke/stiffness tangential history cohesion {cohesion} primitive type 1 zplane 0.0
fix integr all nve/sphere
variable vx atom 0.05*sin(7919*x+104729*y+1299709*z)
variable vy atom 0.05*sin(15485863*x+32452843*y+49979687*z)
velocity all set v_vx v_vy 0.0
compute er all erotate/sphere
compute zs all reduce sum z
variable vz atom vz*vz
compute vzs all reduce sum v_vz
thermo_style custom step ke c_er c_zs c_vzs
thermo_modify format float %.15g
thermo 100
run {steps}
"""


@pytest.mark.stock
def test_unbonded_contact_is_stock_tangential_history(run_liggghts, stock_bin):
    ours = run_liggghts(settling_script("bond/linear").replace("cohesion bond/linear primitive",
                                                               "cohesion off primitive"))
    ours_off = run_liggghts(settling_script("off"), subdir="off")
    stock = run_liggghts(settling_script("off"), subdir="stock", binary=stock_bin)
    a, b, c = ours.last_thermo(), ours_off.last_thermo(), stock.last_thermo()
    # the scene exercises the contact law: friction spins the spheres up
    assert a["er"][-1] > 1e-3 * a["KinEng"].max() > 0
    # same binary: bit for bit
    for col in ("KinEng", "er", "zs", "vzs"):
        assert np.array_equal(a[col], b[col]), col
    # stock binary (other compiler flags): same physics to rounding
    for col in ("KinEng", "er", "zs", "vzs"):
        assert np.allclose(a[col], c[col], rtol=1e-6, atol=1e-12), col


def test_walls_with_bond_model_are_unbonded(run_liggghts):
    """fix wall/gran accepts the bond models; walls never bond: a sphere pressed 5e-7 m into
    the floor is pushed off with all the stored energy 0.5*kn*delta^2 and flies away."""
    overlap = 5e-7
    script = sc.header(boundary="p p f") + f"""create_atoms 1 single 0 0 {0.5 * D - overlap} units box
set atom * diameter {D} density {sc.RHO}
neighbor 2e-4 bin
neigh_modify delay 0
{sc.properties()}{sc.pair_style()}timestep 1e-9
fix floor all wall/gran model hooke/stiffness tangential bond/history cohesion bond/linear rolling_friction bond/width primitive type 1 zplane 0.0
fix integr all nve/sphere
form_bonds
compute bs all bond/stats
variable zz equal z[1]
thermo_style custom step ke v_zz c_bs[1]
thermo_modify format float %.15g
thermo 100
run 3000
"""
    run = run_liggghts(script)
    assert "form_bonds: 0 bonds formed" in run.output
    b = run.last_thermo()
    assert b["zz"][-1] > 0.5 * D + 1e-6
    assert abs(b["KinEng"][-1] - 0.5 * KN * overlap**2) <= 1e-4 * 0.5 * KN * overlap**2


# ---------------------------------------------------------------------- bad input

BAD_INPUTS = [
    ("negative tensile strength",
     lambda s: s.replace("bondTensileStrength peratomtypepair 1 100.0",
                         "bondTensileStrength peratomtypepair 1 -5.0"),
     ["bondTensileStrength = -5", ">= 0"]),
    ("negative shear strength",
     lambda s: s.replace("bondShearStrength peratomtypepair 1 50.0",
                         "bondShearStrength peratomtypepair 1 -1.0"),
     ["bondShearStrength = -1", ">= 0"]),
    ("missing tensile strength",
     lambda s: s.replace("fix bondTensileStrength", "#"),
     ["bondTensileStrength"]),
    ("both envelopes",
     lambda s: s.replace("rolling_friction bond/width ",
                         "rolling_friction bond/width envelope_cutoff on envelope_slip on"),
     ["envelope_cutoff", "envelope_slip"]),
    ("negative gap tolerance",
     lambda s: s.replace("rolling_friction bond/width ",
                         "rolling_friction bond/width bond_gap_tolerance -1e-6"),
     ["bond_gap_tolerance = -1e-06", ">= 0"]),
    ("form_bonds without bond model",
     lambda s: s.replace("tangential bond/history cohesion bond/linear", "tangential history cohesion off"),
     ["form_bonds", "cohesion bond/linear"]),
    ("Hertz springs",
     lambda s: s.replace("model hooke/stiffness", "model hertz").replace(
         "pair_style", "fix Y all property/global youngsModulus peratomtype 1e9\n"
         "fix P all property/global poissonsRatio peratomtype 0.3\n"
         "fix e all property/global coefficientRestitution peratomtypepair 1 0.9\npair_style", 1),
     ["hooke/stiffness"]),
    ("negative width ratio",
     lambda s: s.replace("rollingWidthRatio peratomtypepair 1 0.1",
                         "rollingWidthRatio peratomtypepair 1 -0.1"),
     ["rollingWidthRatio = -0.1", ">= 0"]),
    ("zero rolling stiffness",
     lambda s: s.replace("pair_style",
                         "fix krs all property/global rollingStiffnessOverride peratomtypepair 1 0\n"
                         "pair_style", 1),
     ["rollingStiffnessOverride = 0", "> 0"]),
]


@pytest.mark.parametrize("name,edit,words", BAD_INPUTS, ids=[b[0] for b in BAD_INPUTS])
def test_bad_input_is_a_clear_error(run_liggghts, name, edit, words):
    script = edit(sc.pair_script(D, 10))
    run = run_liggghts(script, check=False)
    assert run.returncode != 0
    msg = run.error_message()
    assert msg, run.output[-2000:]
    for w in words:
        assert w in msg, msg


def planar_pair_script(z1, z2):
    """The bonded pair in 2D with fix enforce2d, its disks at z1 and z2."""
    script = sc.pair_script(D, 10, dimension=2).replace(
        "form_bonds\n", "fix e2d all enforce2d\nform_bonds\n", 1)
    script = script.replace("create_atoms 1 single 0 0 0 units box",
                            f"create_atoms 1 single 0 0 {z1!r} units box", 1)
    return script.replace(f"create_atoms 1 single {D!r} 0 0 units box",
                          f"create_atoms 1 single {D!r} 0 {z2!r} units box", 1)


def test_planar_bonds_need_one_plane(run_liggghts):
    """The planar kernels leave z out of a bond's kinematics: disks at two z are refused,
    naming the z range; disks sharing a z off 0 run, with the in-plane bond formed."""
    run = run_liggghts(planar_pair_script(0.0, 2e-4), check=False)
    assert run.returncode != 0
    msg = run.error_message()
    for w in ["same z", "from 0 to 0.0002", "z = 0"]:
        assert w in msg, msg
    run = run_liggghts(planar_pair_script(2e-4, 2e-4))
    assert run.last_thermo()["bs[1]"][-1] == 1


# ------------------------------------------------ breaks per fix swell/shrink phase

def swelling_lattice(fix_line, steps):
    script = sc.lattice_script(thermal=0.0, drift=0.0, steps=steps)
    script = script.replace("compute bs all bond/stats",
                            fix_line + "\ncompute bs all bond/stats")
    script = script.replace("thermo_style custom step c_bs[1] c_bs[2] c_bs[3] c_bs[6]",
                            "variable phase equal f_sw[1]\n"
                            "thermo_style custom step v_phase c_bs[1] c_bs[2] c_bs[3] c_bs[4] "
                            "c_bs[5] c_bs[6]")
    return script.replace("thermo 50", "thermo 10")


def test_breaks_counted_in_the_shrinking_phase(run_liggghts):
    """A confined bonded packing swells 0.2 % (uniform compression: nothing breaks) and then
    shrinks 0.4 %: every bond opens a gap and breaks in tension while shrinking."""
    fix = "fix sw all swell/shrink alpha_sw -0.002 T_sw 1e-5 alpha_sh 0.004 T_sh 1e-5"
    b = run_liggghts(swelling_lattice(fix, 2000)).last_thermo()
    swelling = b["phase"] == 1
    assert swelling.any() and (b["phase"] == 3).any()
    assert np.all(b["bs[1]"][swelling] == 432)
    end = {k: b[k][-1] for k in b}
    assert end["bs[1]"] == 0 and end["bs[2]"] == 432
    assert end["bs[5]"] == 432 and end["bs[4]"] == 0


def test_breaks_counted_in_the_swelling_phase(run_liggghts):
    """One particle swells 1 %: it pushes its neighbours apart from theirs, whose bonds
    break while it swells; breaks are booked to the phase in which they happen."""
    fix = ("group clay id 80\n"
           "fix sw clay swell/shrink alpha_sw -0.01 T_sw 1e-5 alpha_sh 0.01 T_sh 1e-5")
    b = run_liggghts(swelling_lattice(fix, 2000)).last_thermo()
    end = {k: b[k][-1] for k in b}
    broken = end["bs[2]"] + end["bs[3]"]
    assert end["bs[4]"] > 0
    assert end["bs[4]"] + end["bs[5]"] <= broken
    assert end["bs[1]"] + broken == end["bs[6]"] == 432
    # nothing breaks before the swelling starts; every break while it swells is booked to it
    swelling = b["phase"] == 1
    brk = b["bs[2]"] + b["bs[3]"]
    assert np.array_equal(b["bs[4]"][swelling], brk[swelling])


def test_no_phase_counts_without_swell_fix(run_liggghts):
    run = run_liggghts(sc.lattice_script(thermal=1.0, steps=100).replace(
        "c_bs[6]", "c_bs[6] c_bs[4] c_bs[5]"))
    end = run.last_thermo()
    assert end["bs[2]"][-1] + end["bs[3]"][-1] > 0
    assert end["bs[4]"][-1] == 0 and end["bs[5]"][-1] == 0


# --------------------------------------------------------------- example and plot

def test_example_bonded_mudstone_runs_and_plots(run_liggghts, tmp_path):
    import subprocess
    import sys
    example = REPO / "examples" / "bonded_mudstone_2d" / "in.bonded_mudstone_2d"
    run = run_liggghts(example.read_text(), subdir="example")
    assert "form_bonds: 1353 bonds formed" in run.output
    d = np.loadtxt(run.workdir / "bond_stats.txt", comments="#", ndmin=2)
    phase, intact, tension, shear, swell, shrink, formed = d[:, 1:8].T
    assert np.all(intact + tension + shear == formed)
    assert np.all(swell + shrink <= tension + shear)
    assert np.all(np.diff(intact) <= 0)  # no bond re-forms
    # breaks while swelling do not grow over sampling intervals without swelling, and
    # likewise for shrinking (an interval may straddle a phase change)
    def outside(code):
        return (phase[1:] != code) & (phase[:-1] != code)
    assert np.all(np.diff(swell)[outside(1)] == 0)
    assert np.all(np.diff(shrink)[outside(3)] == 0)
    assert swell[-1] > shrink[-1] > 0
    png = tmp_path / "bond_stats.png"
    subprocess.run([sys.executable, str(REPO / "postprocess" / "plot_bond_stats.py"),
                    str(run.workdir / "bond_stats.txt"), str(png)], check=True)
    assert png.stat().st_size > 10000


# ------------------------------------------------------------------- wet shear strength

WET_T_MU, WET_C_MU = 10.0, 5.0


@pytest.mark.parametrize("envelope", ["shifted", "cutoff"])
def test_wet_bond_breaks_in_shear_at_the_softened_envelope(run_liggghts, envelope):
    """bondShearStrengthWet and bondTensileStrengthWet with fix moisture: particles holding
    theta = 0.2 and 0.8 (pair mean 0.5) give c_mu = 27.5 N, t_mu = 55 N. Sheared at
    Fn = 10 N the bond breaks at c + mu*(Fn + t) = 60 N (shifted) or c + mu*Fn = 32.5 N
    (cut-off), not at the dry 105 N or 55 N, and the break counts as wet-weakened."""
    theta = 0.5
    c_wet = C_MU + (WET_C_MU - C_MU) * theta
    t_wet = T_MU + (WET_T_MU - T_MU) * theta
    props = (f"fix tw all property/global bondTensileStrengthWet peratomtypepair 1 {WET_T_MU!r}\n"
             f"fix cw all property/global bondShearStrengthWet peratomtypepair 1 {WET_C_MU!r}\n")
    script = sheared_pair(10.0, envelope).replace("pair_style gran", props + "pair_style gran", 1)
    water = ("fix m all moisture D 1e-30 coordination 6\nrun 0\n"
             "set atom 1 property/atom moistureTheta 0.2\n"
             "set atom 2 property/atom moistureTheta 0.8\n")
    script = script.replace("form_bonds\n", "form_bonds\n" + water)
    script = script.replace("thermo_style custom step", "compute wet all reduce sum "
                            "f_bondEvents[8]\nthermo_style custom step", 1)
    script = script.replace("c_bs[6] c_tq1", "c_bs[6] c_wet c_tq1")
    run = run_liggghts(script)
    b, fn, ft, r = rows(run)
    intact = b["bs[1]"] == 1
    assert intact[0] and not intact[-1]
    last = np.nonzero(intact)[0][-1]
    limit = c_wet + MU * (fn[last] + (t_wet if envelope == "shifted" else 0.0))
    assert 9.0 < fn[last] <= 10.0   # the shear path lengthens the pair slightly
    assert ft[last] <= limit * (1 + 1e-9)
    assert limit - ft[last] <= 0.01 * limit
    assert b["bs[3]"][-1] == 1 and b["bs[2]"][-1] == 0 and b["wet"][-1] == 1


# --------------------------------------------- a broken pair that lost its history

FAR_APART = sc.header() + f"""create_atoms 1 single 0 0 0 units box
create_atoms 1 single 0.000999 0 0 units box
set atom * diameter {D} density {sc.RHO}
neighbor 2e-4 bin
neigh_modify delay 0
{sc.properties()}{sc.pair_style()}timestep 1e-7
group a2 id 2
form_bonds
compute bs all bond/stats
variable dx equal x[2]-x[1]
thermo_style custom step v_dx c_bs[1] c_bs[2] c_bs[3] c_bs[6]
thermo_modify format float %.15g
thermo 100
# pulled 0.5 mm apart: the bond breaks in tension at a 1 um gap, then the pair leaves the
# neighbour list (cutoff D + skin 0.2 mm) and LIGGGHTS drops its contact history
fix mv a2 move linear 1 0 0
run 5000
unfix mv
fix mv a2 move linear -1 0 0
run 5000
unfix mv
form_bonds
run 10
"""


def test_broken_pair_that_left_the_neighbour_list_bonds_again(run_liggghts):
    """The doc's restriction: a broken pair that separates beyond the contact distance
    loses its history like any contact, so a later form_bonds bonds it again when it
    touches (unlike a broken pair that stays near, test_no_rebonding_after_break)."""
    run = run_liggghts(FAR_APART)
    # blocks: form_bonds' run 0, the pull, the push back, form_bonds' run 0, the last run
    pull, back, end = run.thermo[-4], run.thermo[-3], run.thermo[-1]
    assert pull["bs[2]"][-1] == 1 and pull["bs[1]"][-1] == 0
    assert pull["dx"][-1] - D > 2e-4 + 1e-4          # beyond the neighbour cutoff
    assert back["dx"][-1] == pytest.approx(0.000999, abs=1e-12)
    lines = [l for l in run.output.splitlines() if l.startswith("form_bonds:")]
    assert lines == ["form_bonds: 1 bonds formed (0 of them across a gap)"] * 2
    assert np.all(end["bs[1]"] == 1) and np.all(end["bs[6]"] == 2) and np.all(end["bs[2]"] == 1)


def test_wet_strengths_without_fix_moisture_warn_and_keep_the_dry_strength(run_liggghts):
    """bondTensileStrengthWet without fix moisture: a warning, and the bond breaks at the
    dry t_mu = 100 N (not the wet 10 N)."""
    props = f"fix tw all property/global bondTensileStrengthWet peratomtypepair 1 {WET_T_MU!r}\n"
    run = run_liggghts(sc.pair_script(D, 1200, velocity=(PULL, 0, 0), extra_props=props))
    assert ("cohesion bond/linear: wet bond strengths are defined but there is no fix "
            "moisture: bonds keep their dry strengths") in run.output
    b, fn, ft, r = rows(run)
    intact = b["bs[1]"] == 1
    assert intact[0] and not intact[-1]
    assert abs(-fn[intact].min() - T_MU) <= 0.01 * T_MU


@pytest.mark.parametrize("bath,column", [("immerse 1e9 h_wet 1e-6", "bs[4]"),
                                         ("immerse 0 dry 1e9 h_dry 1e-6", "bs[5]")])
def test_break_while_the_water_rises_or_falls_counts_as_swelling_or_shrinking(
        run_liggghts, bath, column):
    """With fix moisture and no fix swell/shrink, a break counts as swelling while both
    particles take up water (column 4), as shrinking while both dry (column 5), never as
    'other' (column 7): a pair pulled apart in a slow bath (theta moves ~1e-4 by the break)."""
    water = (f"fix m all moisture D 1e-30 coordination 6 time_scale 1e3 cycles 1 {bath}\n")
    if "dry" in bath:
        water += ("run 0\nset atom * property/atom moistureTheta 0.5\n")
    script = sc.pair_script(D, 1200, velocity=(PULL, 0, 0), thermo_every=100).replace(
        "form_bonds\n", "form_bonds\n" + water).replace(
        "c_bs[6]", "c_bs[6] c_bs[4] c_bs[5] c_bs[7]")
    b = run_liggghts(script).last_thermo()
    assert b["bs[2]"][-1] == 1 and b["bs[1]"][-1] == 0
    others = {"bs[4]", "bs[5]", "bs[7]"} - {column}
    assert b[column][-1] == 1 and all(b[c][-1] == 0 for c in others)
