#!/usr/bin/env python3
"""The bond law's speed against stock LIGGGHTS as a stock user runs the same scene, and
against YADE's CohFrictMat (issue 11). A benchmark, not a test: it records its figures.

    /usr/bin/python3 bench/bench_law_speed.py [--reps 3] [--steps 2000] [--dims 2d 3d]
        [--procs 1 2] [--yade-steps 200] [--before-binary PATH] [--out NAME]

Scenes (made once, cached in --specimens). Each is a dense packing at rest for every
contestant, so that stock does the contact work its users' packings make it do:
  2d: the dense 100 x 100 mm specimen of input-scripts/specimen (10,531 disks, D uniform
      0.8-1.2 mm, porosity 0.17, seed 1) under gravity on a floor, between two side walls at
      its edges. Without the side walls an unbonded square slumps like a sand pile: stock's
      contacts fall from 17,330 to 6,600 within 1,000 steps and stay near 8,000, so stock
      plain timed half the contact work of the bonded specimen;
  3d: a simple-cubic block of 25^3 = 15,625 spheres (d 2 mm) filling a periodic box, its
      neighbours overlapping by 1e-4 d, no gravity: 46,875 contacts (bonds) that stay
      loaded and at rest for every contestant (a free block springs apart without bonds).
      YADE runs the same periodic block, Debian LAMMPS (/usr/bin/lmp) 'gran/hooke/history'
      the same block with the same springs (bench_pair_loop_profile.lammps_block).
The bonded laws run on our bonded pair loop (the default), on it in stock's arithmetic
('pair_loop bitwise': the *_bitwise_loop contestants) and on LIGGGHTS' own loop
('pair_loop stock': the *_stock_loop contestants).
Springs as the paper (Sec. 4 and 5): kn 1e8 (2D) / 1e7 (3D) N/m, kt = kn/4, dt 5e-7 / 2e-7 s,
damping ratio 0.05, mu 0.5; t_mu = 100 N, c_mu = 0 (2D) / 50 N (3D), b = 0.1: every bond stays intact in the timed run
(checked: intact = formed at the end, else the run is rejected).

Neighbour settings, stated beside every figure:
  stock contestants: 'neighbor 0.1 d bin', 'neigh_modify delay 0' and nothing else: a static
      bonded scene needs no more for stock, and no contact_distance_factor (stock's 1.0);
  our law: the same skin and delay; it registers the contact distance factor it needs itself
      (1 + the reach of its bonds; 1.05 here), as a user of it gets without asking.
Contestants alternate within each repeat; ratios are taken between runs of one repeat, to
Debian's stock plain 'hooke/stiffness tangential history' in that repeat. Times are
LIGGGHTS' own "Loop time"; YADE's is the wall time of O.run(steps) inside YADE. On a loaded
machine wall time scatters with the other processes' share of the cores, so the CPU time of
each whole run (start-up included, getrusage of the child processes) is recorded too.
Results: bench/results/<out>.json and a Markdown table on stdout.
"""
import argparse
import json
import os
import platform
import resource
import statistics
import subprocess
import tempfile
from datetime import datetime, timezone
from pathlib import Path

from slaking_tools import harness
from slaking_tools.scene import header as scene_header
from slaking_tools.bench.packings import specimen, specimen_edges
from slaking_tools.logs import last_loop_time
from slaking_tools.paths import REPO

D = {"2d": 1e-3, "3d": 2e-3}
KN = {"2d": 1e8, "3d": 1e7}
DT = {"2d": 5e-7, "3d": 2e-7}
RHO = 2600.0
N3D = 25

LAWS = {
    "stock": "tangential history cohesion off rolling_friction off",
    "sjkr_epsd2": "tangential history cohesion sjkr rolling_friction epsd2",
    "bond": "tangential bond/history cohesion bond/linear rolling_friction off",
    "paper": "tangential bond/history cohesion bond/linear rolling_friction bond/width",
}


def with_loop(text, loop):
    """The scene on another pair loop of the bonded laws (docs/pair_loop.txt): 'stock',
    LIGGGHTS' own, or 'bitwise', ours in stock's arithmetic, instead of the default 'bonded'."""
    lines = [line + f" pair_loop {loop}" if line.startswith("pair_style gran") and "bond/linear" in line
             else line for line in text.splitlines()]
    return "\n".join(lines) + "\n"


def mass(dim, d):
    return RHO * (3.14159265 * d * d / 4 if dim == "2d" else 3.14159265 * d ** 3 / 6)


def scene(dim, data, steps, law, bonds):
    d, kn = D[dim], KN[dim]
    m_star = mass(dim, d) / 2
    gn = 2 * 0.05 * (kn / m_star) ** 0.5
    gt = 2 * 0.05 * (kn / 4 / m_star) ** 0.5
    lines = scene_header(dimension=2 if dim == "2d" else 3,
                         boundary="m m p" if dim == "2d" else "p p p").splitlines()
    if dim == "2d":
        lines += [f"read_data {data}", f"set group all density {RHO}"]
        left, right, low = specimen_edges(data)
        walls = [f"yplane {low!r}", f"xplane {left!r}", f"xplane {right!r}"]
        gravity = "0.0 -1.0 0.0"
    else:
        a = d * (1 - 1e-4)
        lines += [f"lattice sc {a!r} origin 0.5 0.5 0.5",
                  f"region box block 0 {N3D} 0 {N3D} 0 {N3D} units lattice",
                  "create_box 1 box", "create_atoms 1 box", f"set group all diameter {d!r} density {RHO}"]
        walls, gravity = [], None
    lines += [
        f"neighbor {0.1 * d!r} bin", "neigh_modify delay 0", f"timestep {DT[dim]}",
        f"fix p_kn all property/global kn peratomtypepair 1 {kn}",
        f"fix p_kt all property/global kt peratomtypepair 1 {kn / 4}",
        f"fix p_gn all property/global gamman peratomtypepair 1 {gn!r}",
        f"fix p_gt all property/global gammat peratomtypepair 1 {gt!r}",
        "fix p_mu all property/global coefficientFriction peratomtypepair 1 0.5",
        "fix p_tmu all property/global bondTensileStrength peratomtypepair 1 100",
        f"fix p_cmu all property/global bondShearStrength peratomtypepair 1 {0 if dim == '2d' else 50}",
        "fix p_b all property/global rollingWidthRatio peratomtypepair 1 0.1",
        # sjkr + epsd2: the stock user's cohesion and rolling (mu_r = 2b, see docs)
        "fix p_crf all property/global coefficientRollingFriction peratomtypepair 1 0.2",
        "fix p_ced all property/global cohesionEnergyDensity peratomtypepair 1 1e5",
        f"pair_style gran model hooke/stiffness {LAWS[law]}", "pair_coeff * *",
    ]
    for w, plane in enumerate(walls):
        lines.append(f"fix wall{w} all wall/gran model hooke/stiffness tangential history primitive type 1 {plane}")
    lines.append("fix integrate all nve/sphere")
    if gravity:
        lines.append(f"fix weight all gravity 9.81 vector {gravity}")
    if dim == "2d":
        lines.append("fix flat all enforce2d")
    # pairs in contact, at the start and the end: the work each contestant does per step
    lines += ["compute touching all contact/atom", "compute pairs all reduce sum c_touching"]
    if bonds:
        lines += ["form_bonds", "compute bs all bond/stats",
                  "thermo_style custom step atoms ke c_pairs c_bs[1] c_bs[6]"]
    else:
        lines.append("thermo_style custom step atoms ke c_pairs")
    lines += [f"thermo {steps}", f"run {steps}"]
    return "\n".join(lines) + "\n"


def contestants(dim, data, steps, before):
    s = lambda law, bonds=False: scene(dim, data, steps, law, bonds)  # noqa: E731
    c = {
        "stock_debian": dict(text=s("stock"), binary=harness.STOCK_BINARY),
        "sjkr_epsd2_debian": dict(text=s("sjkr_epsd2"), binary=harness.STOCK_BINARY),
        "stock_ours": dict(text=s("stock")),
        "bond_none_formed": dict(text=s("bond")),
        "bond_intact": dict(text=s("bond", True), bonds=True),
        "paper_intact": dict(text=s("paper", True), bonds=True),
        "bond_intact_bitwise_loop": dict(text=with_loop(s("bond", True), "bitwise"), bonds=True),
        "paper_intact_bitwise_loop": dict(text=with_loop(s("paper", True), "bitwise"), bonds=True),
        "bond_intact_stock_loop": dict(text=with_loop(s("bond", True), "stock"), bonds=True),
        "paper_intact_stock_loop": dict(text=with_loop(s("paper", True), "stock"), bonds=True),
    }
    if dim == "3d":
        from slaking_tools.bench.bench_pair_loop_profile import LAMMPS_BINARY, lammps_block
        c["lammps_gran_hooke_history"] = dict(text=lammps_block(steps), binary=LAMMPS_BINARY)
    if before:
        c["bond_intact_before"] = dict(text=s("bond", True), binary=before, bonds=True)
        c["paper_intact_before"] = dict(text=s("paper", True), binary=before, bonds=True)
    return c


def child_cpu_seconds():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run_liggghts(c, workdir, nprocs):
    """(loop seconds, steps, atoms, CPU seconds of the whole process tree, pairs in contact
    at the start and the end of the timed run, and intact bonds)."""
    cpu0 = child_cpu_seconds()
    run = harness.run(c["text"], workdir, nprocs=nprocs, binary=c.get("binary") or harness.OUR_BINARY)
    cpu = child_cpu_seconds() - cpu0
    loop = last_loop_time(run.output)
    last = run.last_thermo()
    pairs = last["pairs" if "pairs" in last else "c_pairs"]  # LIGGGHTS drops the c_, LAMMPS not
    work = {"pairs_touching_start": int(pairs[0] / 2), "pairs_touching_end": int(pairs[-1] / 2)}
    if c.get("bonds"):
        intact, formed = last["bs[1]"][-1], last["bs[6]"][-1]
        if not intact == formed > 0:
            raise SystemExit(f"{workdir}: {intact} bonds intact of {formed} formed: not all intact")
        work["bonds_intact"] = int(intact)
    return loop.seconds, loop.steps, loop.atoms, cpu, work


YADE_SCRIPT = """
import time
from yade import utils
n, d, steps = {n}, {d!r}, {steps}
r = d / 2
a = d * (1 - 1e-4)
O.periodic = True
O.cell.hSize = Matrix3(n * a, 0, 0, 0, n * a, 0, 0, 0, n * a)
O.materials.append(CohFrictMat(young={young!r}, poisson=0.25, density={rho}, frictionAngle=0.4636,
    normalCohesion={ncoh!r}, shearCohesion={scoh!r}, momentRotationLaw=True, isCohesive=True, etaRoll=0.1))
for i in range(n):
    for j in range(n):
        for k in range(n):
            O.bodies.append(utils.sphere(((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a), r))
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist={skin!r}),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D()],
                    [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True, setCohesionOnNewContacts=False)],
                    [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True, always_use_moment_law=True)]),
    NewtonIntegrator(damping=0.0, gravity=(0, 0, 0)),
]
O.dt = {dt!r}
O.run(10, True)
bonded = sum(1 for i in O.interactions if i.isReal and i.phys.cohesionBroken == False)
t0 = time.time()
O.run(steps, True)
wall = time.time() - t0
still = sum(1 for i in O.interactions if i.isReal and i.phys.cohesionBroken == False)
print("YADE_RESULT", len(O.bodies), steps, wall, bonded, still)
"""


def run_yade(steps, workdir):
    """YADE 2023.02 CohFrictMat on the 3D block, one thread; (seconds, steps, atoms)."""
    harness.ensure_bench_tool("yade")  # Debian's 2023.02; --yade-steps 0 leaves it out
    d = D["3d"]
    # kn = E*r for two equal spheres in YADE's FrictPhys: E = kn/r gives the same kn
    young = KN["3d"] / (d / 2)
    # strengths are stresses times r^2 (CohFrictMat): 100 N and 50 N as in LIGGGHTS
    text = YADE_SCRIPT.format(n=N3D, d=d, steps=steps, young=young, rho=RHO,
                              ncoh=100 / (d / 2) ** 2, scoh=50 / (d / 2) ** 2,
                              skin=0.1 * d, dt=DT["3d"])
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "block.py").write_text(text)
    out = subprocess.run(["yade", "-j1", "-n", "-x", "block.py"], cwd=workdir, text=True,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=3600).stdout
    line = [l for l in out.splitlines() if l.startswith("YADE_RESULT")]
    if not line:
        raise SystemExit("YADE failed:\n" + out[-3000:])
    _, atoms, steps, wall, bonded, still = line[-1].split()
    if int(still) != int(bonded) or int(bonded) == 0:
        raise SystemExit(f"YADE: {still} of {bonded} bonds intact at the end")
    return float(wall), int(steps), int(atoms)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--dims", nargs="+", default=["2d", "3d"])
    ap.add_argument("--procs", nargs="+", type=int, default=[1, 2])
    ap.add_argument("--yade-steps", type=int, default=200, help="0: no YADE")
    ap.add_argument("--before-binary", help="a build from before a change, timed alongside")
    ap.add_argument("--only", nargs="+", help="these contestants only (stock_debian always: the reference)")
    ap.add_argument("--specimens", default=str(Path.home() / ".cache" / "slaking-dem" / "bench"))
    ap.add_argument("--out", default="law_speed")
    args = ap.parse_args()

    record = {"benchmark": __doc__.split("\n")[0], "date": datetime.now(timezone.utc).isoformat(timespec="seconds"),
              "machine": platform.node(), "cpu": platform.processor(),
              "settings": {"stock": "neighbor 0.1 d bin, neigh_modify delay 0, contact_distance_factor 1.0 (default)",
                           "ours": "neighbor 0.1 d bin, neigh_modify delay 0, contact_distance_factor registered by the law (1.05)"},
              "steps": args.steps, "runs": {}}
    with tempfile.TemporaryDirectory() as tmp:
        for dim in args.dims:
            data = specimen("2d", args.specimens) if dim == "2d" else None
            cs = contestants(dim, data, args.steps, args.before_binary)
            if args.only:
                cs = {k: v for k, v in cs.items() if k == "stock_debian" or k in args.only}
            for nprocs in args.procs:
                label = f"{dim}_np{nprocs}"
                runs = {name: [] for name in cs}
                cpu = {name: [] for name in cs}
                work = {}
                for rep in range(args.reps):
                    for name, c in cs.items():
                        sec, steps, atoms, cpu_s, w = run_liggghts(c, Path(tmp) / f"{label}_{name}_{rep}", nprocs)
                        runs[name].append(sec)
                        cpu[name].append(cpu_s)
                        work[name] = w
                        print(f"[{label}] rep {rep + 1}/{args.reps} {name:20s} {sec:8.3f} s "
                              f"{atoms * steps / sec / nprocs:.3g} particle-steps/s/core "
                              f"(load {os.getloadavg()[0]:.1f})", flush=True)
                    if dim == "3d" and nprocs == 1 and args.yade_steps:
                        sec, ysteps, yatoms = run_yade(args.yade_steps, Path(tmp) / f"yade_{rep}")
                        # per particle-step, scaled to the LIGGGHTS step count
                        runs.setdefault("yade_cohfrictmat", []).append(sec * args.steps / ysteps)
                        print(f"[{label}] rep {rep + 1}/{args.reps} yade_cohfrictmat     {sec:8.3f} s for "
                              f"{ysteps} steps, {yatoms * ysteps / sec:.3g} particle-steps/s", flush=True)
                ref = runs["stock_debian"]
                summary = {}
                for name, secs in runs.items():
                    ratios = [s / r for s, r in zip(secs, ref)]
                    cpu_ratios = ([c / r for c, r in zip(cpu[name], cpu["stock_debian"])]
                                  if name in cpu else None)
                    summary[name] = {"seconds": secs, "cpu_seconds_whole_run": cpu.get(name), "work": work.get(name),
                                     "cpu_time_over_stock_plain": cpu_ratios and statistics.median(cpu_ratios),
                                     "particle_steps_per_s_per_core": atoms * args.steps / statistics.median(secs) / nprocs,
                                     "time_over_stock_plain": {"median": statistics.median(ratios),
                                                               "min": min(ratios), "max": max(ratios)}}
                record["runs"][label] = {"atoms": atoms, "procs": nprocs, "contestants": summary}
                print(f"\n{label}: {atoms} particles, {args.steps} steps, {nprocs} rank(s)")
                print("| contestant | pairs in contact, start / end | intact bonds | particle-steps/s/core | "
                      "loop time / Debian stock plain: median (min..max) | CPU time of the whole run / Debian stock plain |")
                print("| --- | --- | --- | --- | --- | --- |")
                for name, s in summary.items():
                    r = s["time_over_stock_plain"]
                    c = s["cpu_time_over_stock_plain"]
                    w = s["work"] or {}
                    pairs = f"{w['pairs_touching_start']} / {w['pairs_touching_end']}" if w else "-"
                    print(f"| {name} | {pairs} | {w.get('bonds_intact', '-')} | {s['particle_steps_per_s_per_core']:.3g} | "
                          f"{r['median']:.2f} ({r['min']:.2f}..{r['max']:.2f}) | "
                          f"{'-' if c is None else f'{c:.2f}'} |")
                print(flush=True)
    out = REPO / "bench" / "results" / f"{args.out}.json"
    out.write_text(json.dumps(record, indent=2) + "\n")
    print(f"written to {out}")


if __name__ == "__main__":
    main()
