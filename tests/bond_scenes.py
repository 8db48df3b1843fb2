"""Input-script builders for the bond and rolling tests (single pairs and small packings).

SI units; particles of diameter D = 1 mm and density 2600 kg/m^3 as in the paper,
kn = 1e8 N/m, kt = 2.5e7 N/m, mu = 0.5, b = 0.1 unless a test says otherwise.
"""
from __future__ import annotations

import numpy as np

from slaking_tools import scene

D = 1e-3
RHO = 2600.0
KN = 1e8
KT = 2.5e7
MU = 0.5


def properties(t_mu=100.0, c_mu=50.0, mu=MU, kn=KN, kt=KT, b=0.1, gamman=0.0, gammat=0.0,
               ntypes=1, extra=""):
    """fix property/global lines for all type pairs (same values for every pair)."""
    def pp(name, value):
        vals = " ".join([repr(float(value))] * (ntypes * ntypes))
        return f"fix {name} all property/global {name} peratomtypepair {ntypes} {vals}\n"
    text = pp("kn", kn) + pp("kt", kt) + pp("gamman", gamman) + pp("gammat", gammat)
    text += pp("coefficientFriction", mu)
    if t_mu is not None:
        text += pp("bondTensileStrength", t_mu)
    if c_mu is not None:
        text += pp("bondShearStrength", c_mu)
    if b is not None:
        text += pp("rollingWidthRatio", b)
    return text + extra


def pair_style(cohesion="bond/linear", rolling="bond/width", settings="", tangential=None):
    """tangential: bond/history with the bond model, stock history without it."""
    if tangential is None:
        tangential = "bond/history" if cohesion == "bond/linear" else "history"
    return (f"pair_style gran model hooke/stiffness tangential {tangential} cohesion {cohesion} "
            f"rolling_friction {rolling} {settings}\npair_coeff * *\n")


def header(dimension=3, box=0.01, boundary="f f f"):
    zlo, zhi = (-box, box)
    if dimension == 2:
        boundary = boundary.rsplit(" ", 1)[0] + " p"
        zlo, zhi = (-D, D)
    return (scene.header(dimension=dimension, boundary=boundary)
            + scene.box((-box, -box, zlo), (box, box, zhi)))


def disks_on_floor(props):
    """The lines after create_atoms of a planar bonded scene on a floor: disks of D and RHO,
    a 0.2 mm skin, the bonded law with props (bonds across gaps up to 1 um), dt 1e-7 s, the
    law's wall variant at y = 0, gravity along -y, fix nve/sphere."""
    return f"""set atom * diameter {D} density {RHO}
neighbor 2e-4 bin
neigh_modify delay 0
{props}{pair_style(settings="bond_gap_tolerance 1e-6")}timestep 1e-7
fix floor all wall/gran model hooke/stiffness tangential bond/history cohesion bond/linear rolling_friction bond/width primitive type 1 yplane 0.0
fix g all gravity 9.81 vector 0 -1 0
fix integr all nve/sphere
"""


def pair_script(separation, steps, velocity=(0.0, 0.0, 0.0), t_mu=100.0, c_mu=50.0, mu=MU,
                settings="", bond=True, dt=1e-7, rolling="bond/width", cohesion="bond/linear",
                extra_props="", omega=None, thermo_every=1, post="", dimension=3):
    """Atom 1 fixed at the origin, atom 2 at x = separation moved at constant velocity
    by fix move (no integration: no rotation unless omega is given). Thermo prints the
    centre distance, the force on atom 2, the bond counts and the torques."""
    vx, vy, vz = velocity
    bond_cmd = "form_bonds\n" if bond else ""
    spin = ""
    if omega is not None:
        spin = f"set atom 1 omega 0 0 {omega[0]}\nset atom 2 omega 0 0 {omega[1]}\n"
    props = properties(t_mu=t_mu, c_mu=c_mu, mu=mu) + extra_props
    return header(dimension) + f"""create_atoms 1 single 0 0 0 units box
create_atoms 1 single {separation!r} 0 0 units box
set atom * diameter {D} density {RHO}
{spin}neighbor 2e-4 bin
neigh_modify delay 0
{props}{pair_style(cohesion, rolling, settings)}timestep {dt}
group a1 id 1
group a2 id 2
{bond_cmd}compute bs all bond/stats
compute tq all property/atom tqz
compute tq1 a1 reduce sum c_tq
fix mv a2 move linear {vx!r} {vy!r} {vz!r}
variable dx equal x[2]-x[1]
variable dy equal y[2]-y[1]
variable fx2 equal fx[2]
variable fy2 equal fy[2]
thermo_style custom step v_dx v_dy v_fx2 v_fy2 c_bs[1] c_bs[2] c_bs[3] c_bs[6] c_tq1
thermo_modify format float %.15g
thermo {thermo_every}
run {steps}
{post}"""


def normal_and_shear(block):
    """Fn (compression > 0) and |Ft| on the pair from atom 2's force, per thermo row."""
    dx, dy = block["dx"], block["dy"]
    r = np.hypot(dx, dy)
    ex, ey = dx / r, dy / r  # from atom 1 to atom 2
    fx, fy = block["fx2"], block["fy2"]
    fn = fx * ex + fy * ey
    ft = np.abs(-fx * ey + fy * ex)
    return fn, ft, r


def lattice_script(nx=6, ny=6, nz=4, steps=300, restart_at=None, read_restart=None,
                   drift=2.0, thermal=0.3, t_mu=2.0, c_mu=1.0, seed=4812, spacing=0.9999,
                   settings=""):
    """A periodic simple-cubic packing of slightly overlapping spheres (spacing > 1: apart,
    bonded across the gaps with settings' bond_gap_tolerance), bonded, with a drift along x
    (atoms migrate between ranks) and random velocities that break some bonds."""
    a = D * spacing
    Lx, Ly, Lz = nx * a, ny * a, nz * a
    if read_restart:
        setup = scene.header(processors="* 1 1") + f"""read_restart {read_restart}
neighbor 2e-4 bin
neigh_modify delay 0
"""
    else:
        setup = scene.header(boundary="p p p", processors="* 1 1") + f"""\
lattice custom {a} a1 1 0 0 a2 0 1 0 a3 0 0 1 basis 0.999 0.5 0.5
region box block 0 {Lx} 0 {Ly} 0 {Lz} units box
create_box 1 box
create_atoms 1 region box
set atom * diameter {D} density {RHO}
neighbor 2e-4 bin
neigh_modify delay 0
"""
    # rebuild every 10 steps: history must survive rebuilds, atoms migrate
    setup += "neigh_modify every 10 check no\n"
    props = properties(t_mu=t_mu, c_mu=c_mu, gamman=0.0, gammat=0.0)
    body = props + pair_style(settings=settings) + "timestep 1e-8\nfix integr all nve/sphere\n"
    if not read_restart:
        body += "form_bonds\n"
        # pseudo-random speeds ~thermal m/s from the positions: the same for the same
        # positions whatever the number of ranks or the atom IDs
        for c, (p, q, r) in zip("xyz", ((7919, 104729, 1299709), (15485863, 32452843, 49979687),
                                       (67867967, 86028121, 104395301))):
            body += (f"variable v{c}r atom {thermal}*sin({p}*x+{q}*y+{r}*z+{seed})\n")
        body += "velocity all set v_vxr v_vyr v_vzr\n"
        body += f"velocity all set {drift} NULL NULL sum yes\n"
    half = Lx / 2  # the rank boundary with 'processors * 1 1' on 2 ranks
    body += f"""compute bs all bond/stats
compute fa all property/atom fx fy fz
variable fmag atom sqrt(fx*fx+fy*fy+fz*fz)
compute fsum all reduce sum v_fmag
variable xs atom x*x
compute xsum all reduce sum v_xs
variable past atom (x>{half})*(x<{half}+2e-5)
compute crossed all reduce sum v_past
thermo_style custom step c_bs[1] c_bs[2] c_bs[3] c_bs[6] c_fsum c_xsum ke c_crossed
thermo_modify format float %.15g
thermo 50
"""
    if restart_at:
        body += f"run {restart_at}\nwrite_restart state.restart\nrun {steps - restart_at}\n"
    else:
        body += f"run {steps}\n"
    return setup + body
