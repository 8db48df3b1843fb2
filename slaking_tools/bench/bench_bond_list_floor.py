"""The floor of a bond list (issue 25's design), measured with our pure kernels, no LIGGGHTS.

    /usr/bin/python3 bench/bench_bond_list_floor.py [--steps 50] [--build-dir build]
        [--liggghts-check] [--cache-sim] [--out bond_list_floor]

bench/bond_list_floor.cpp steps the 3D block of bench_law_speed.py (periodic simple cubic,
25^3 = 15,625 spheres, d 2 mm, overlap 1e-4 d, kn 1e7, kt 2.5e6 N/m, dt 2e-7 s, damping
ratio 0.05, mu 0.5, t_mu 100 N, c_mu 50 N, b 0.1) with every one of its 46,875 contacts in a
structure-of-arrays bond list (bench/bond_list.h): per bond the kinematics, normal spring and
damping, bond_step, forces and torques on both atoms, and for the paper's law the rolling
step of bond/width, as pair_loop bonded's intact-bond path does them. Atoms start with
velocities and spins uniform in +-1e-3 m/s, +-1 rad/s (seed 1), so no branch is taken
for free; no bond breaks (checked).

Built with the liggghts target's flags (CMake option SLAKING_BENCH_BOND_LIST, in --build-dir;
configured there if it is not yet). Counts, not times: the program runs under callgrind for
--steps and 2 x --steps steps, and the difference is the time loop alone. Reported per law:
the bond loop (step_bonds) per bond-step, against our LIGGGHTS loop's pair compute per
contact-step (574 bond, 726 paper's law; stock plain 683: bench/results/pair_path_profile.json),
and the whole step per particle-step; from them the instructions per particle-step a
LIGGGHTS loop would run with the bond list in place of its pair compute (its other parts
as today's, the neighbour list holding no bonded pair), and the loop-time ratio to stock
plain that implies, between two bounds: stock's time per instruction, and our loop's today
(bench/results/pair_path_speed.json).

Checks, asserted before anything is counted (known answers):
  at rest, the net force and torque on every atom are zero to 1e-12 of kn*overlap (and of
      kn*overlap*r): the lattice is symmetric, and exact in binary (bond_list_floor.cpp);
  moving, total linear momentum is conserved to 1e-12 of sum m|v| over 1,000 steps;
  undamped, total energy (kinetic, rotational, normal, shear and rolling springs) stays
      within 1e-6 of itself over 1,000 steps (velocity Verlet's bounded fluctuation; its
      share of the kinetic energy is recorded too).
--liggghts-check: one step of our LIGGGHTS build (bonded pair loop) from the same state
(written as a data file), its per-atom forces and torques against the program's, to 1e-12 of
kn*overlap (kn*overlap*r); on the box's three low faces to the periodic image's rounding,
3 ulp(L) / (2 overlap) = 5e-11, as LIGGGHTS (newton off) evaluates the crossing bonds a second
time there (liggghts_check).
--cache-sim adds valgrind's simulated caches: data accesses and D1 and last-level misses per
bond-step of the whole step, beside bench_pair_loop_profile.py's figures of LIGGGHTS' loop.
Results: bench/results/<out>.json, and Markdown tables on stdout.
"""
import argparse
import json
import os
import platform
import re
import subprocess
import tempfile
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from slaking_tools import harness
from slaking_tools.bench.bench_pair_loop_profile import event_totals
from slaking_tools.readers import read_dump
from slaking_tools.paths import REPO
from slaking_tools.scene import header as scene_header

LAWS = ("bond", "paper")
# our LIGGGHTS loop's contestant of each law in pair_path_profile.json / pair_path_speed.json
LIGGGHTS_CONTESTANT = {"bond": "bond_intact", "paper": "paper_intact"}
# The bond loop's entries in callgrind_annotate's list: with source lines it lists the
# function once per file its lines come from (the kernels', bond_list.h's), and its
# inclusive count under one of them, the largest
BOND_LOOP = re.compile(r"^\s*([0-9,]+) \([ 0-9.]+%\)\s+\S*:int SlakingBondList::step_bonds<")
PROGRAM_TOTAL = re.compile(r"([0-9,]+) \(100.0%\)\s+PROGRAM TOTALS")
# The bond loop's parts: bench/bond_list.h from the line holding each marker to the next
# marker (a name may come twice), and the kernels it inlines, by file.
LOOP_PARTS = [("loop and the bond's indices", "for (int b = 0; b < n; b++)"),
              ("kinematics and damping", "// the kinematics at the contact point"),
              ("bond step", "SlakingBond::BondMemory m;"),
              ("forces and torques on both atoms", "// the force along en plus the shear force"),
              ("rolling", "if (ROLLING) {"),
              ("forces and torques on both atoms", "torque[3*i] += ti_x"),
              (None, "return broken;")]
KERNEL_PARTS = {"bond_step_kernel.h": "bond step", "bond_envelope_kernel.h": "bond step",
                "rolling_resistance_kernel.h": "rolling"}
# a kernel file of two parts: its lines before the marker's line, and from it on
SPLIT_KERNELS = {"bond_pair_kernel.h": ("kinematics and damping", "forces and torques on both atoms",
                                        "struct PairForces {")}
ANNOTATED = re.compile(r"^-- Auto-annotated source: (.+?)\s*$")
LINE_COUNT = re.compile(r"^\s*([0-9,]+|\.)\s")
CALL_LINE = re.compile(r"^\s*[0-9,]+ \([ 0-9.]+%\)\s+=> ")  # a call's cost, inserted below its line
KN, OVERLAP, RADIUS = 1e7, 1e-4 * 2e-3, 1e-3
N_SIDE = 25
REST_TOLERANCE = 1e-12
MOMENTUM_TOLERANCE = 1e-12
ENERGY_TOLERANCE = 1e-6
LIGGGHTS_TOLERANCE = 1e-12


def build(build_dir):
    """The bond_list_floor binary, configured and built in build_dir (one job)."""
    cache = build_dir / "CMakeCache.txt"
    if not cache.exists() or "SLAKING_BENCH_BOND_LIST:BOOL=ON" not in cache.read_text():
        subprocess.run(["cmake", "-S", str(REPO), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
                        "-DSLAKING_BENCH_BOND_LIST=ON"], check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", str(build_dir), "--target", "bond_list_floor", "-j1"],
                   check=True, stdout=subprocess.DEVNULL)
    return build_dir / "bond_list_floor"


def run(binary, law, *args, cwd=None, prefix=()):
    """The program's JSON line for one run; a non-zero exit (a bond broke) raises."""
    cmd = [*prefix, str(binary), "--law", law, *map(str, args)]
    proc = subprocess.run(cmd, cwd=cwd, text=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} exited {proc.returncode}:\n{proc.stdout}\n{proc.stderr[-2000:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def require(value, tolerance, what):
    if not value <= tolerance:
        raise SystemExit(f"check failed: {what} = {value:.3g}, above {tolerance:g}")
    return value


def physics_checks(binary, law):
    """The three known answers; their values."""
    rest = run(binary, law, "--speed", 0, "--spin", 0, "--steps", 10)
    moving = run(binary, law, "--steps", 1000)
    undamped = run(binary, law, "--steps", 1000, "--damping-ratio", 0, "--sample-every", 10)
    checks = {
        "rest_largest_net_force_relative": max(rest["setup_largest_net_force_relative"],
                                               rest["end_largest_net_force_relative"]),
        "rest_largest_net_torque_relative": max(rest["setup_largest_net_torque_relative"],
                                                rest["end_largest_net_torque_relative"]),
        "momentum_change_relative_1000_steps": moving["largest_momentum_change_relative"],
        "undamped_energy_change_relative_1000_steps": undamped["largest_energy_change_relative"],
        "undamped_energy_change_over_kinetic": undamped["largest_energy_change_over_kinetic"],
    }
    require(checks["rest_largest_net_force_relative"], REST_TOLERANCE, f"{law}: net force at rest")
    require(checks["rest_largest_net_torque_relative"], REST_TOLERANCE, f"{law}: net torque at rest")
    require(checks["momentum_change_relative_1000_steps"], MOMENTUM_TOLERANCE, f"{law}: momentum change")
    require(checks["undamped_energy_change_relative_1000_steps"], ENERGY_TOLERANCE,
            f"{law}: undamped energy change")
    return checks, moving


def line_counts(cg_out):
    """{source file: instructions of each of its lines} (callgrind_annotate, whole files)."""
    text = subprocess.run(["callgrind_annotate", "--auto=yes", "--context=1000000", "--show=Ir", str(cg_out)],
                          text=True, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, check=True).stdout
    files, current, header = {}, None, 0
    for line in text.splitlines():
        m = ANNOTATED.match(line)
        if m:
            current, header = files.setdefault(m.group(1), []), 3  # a rule, "Ir", a blank line
        elif header:
            header -= 1
        elif current is not None and line.startswith("-----"):
            current = None
        elif current is not None and not CALL_LINE.match(line):
            count = LINE_COUNT.match(line)
            current.append(int(count.group(1).replace(",", "")) if count and count.group(1) != "." else 0)
    return files


def parts_of(counts, source):
    """{part of the bond loop: instructions} from line counts ({file: per line}) and the lines
    of bench/bond_list.h (LOOP_PARTS, KERNEL_PARTS)."""
    loop = next(c for f, c in counts.items() if f.endswith("bench/bond_list.h"))
    if len(loop) < len(source):
        raise SystemExit(f"callgrind_annotate shows {len(loop)} lines of bond_list.h's {len(source)}")
    start = [next(k for k, text in enumerate(source) if marker in text) for _, marker in LOOP_PARTS]
    parts = {}
    for (name, _), a, b in zip(LOOP_PARTS, start, start[1:]):
        parts[name] = parts.get(name, 0) + sum(loop[a:b])
    for f, c in counts.items():
        name = KERNEL_PARTS.get(Path(f).name)
        if name:
            parts[name] += sum(c)
        if Path(f).name in SPLIT_KERNELS:
            before, after, marker = SPLIT_KERNELS[Path(f).name]
            lines = (REPO / "src-liggghts-addons" / Path(f).name).read_text().splitlines()
            at = next(k for k, text in enumerate(lines) if marker in text)
            parts[before] += sum(c[:at])
            parts[after] += sum(c[at:])
    return parts


def counted(binary, law, steps, workdir, cache_sim):
    """(whole program, bond loop, {part: instructions}, the program's event totals) of a run of
    `steps` steps under callgrind."""
    out = workdir / f"cg_{law}_{steps}.out"
    run(binary, law, "--steps", steps, prefix=["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}"]
        + (["--cache-sim=yes"] if cache_sim else []))
    text = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--auto=no", "--threshold=100", "--show=Ir",
                           str(out)],
                          text=True, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, check=True).stdout
    loop = max(int(m.group(1).replace(",", "")) for m in map(BOND_LOOP.match, text.splitlines()) if m)
    total = int(PROGRAM_TOTAL.search(text).group(1).replace(",", ""))
    return (total, loop, parts_of(line_counts(out), (REPO / "bench/bond_list.h").read_text().splitlines()),
            event_totals(out))


def liggghts_scene(law, data, gamma_n, gamma_t):
    """One step of our build's bonded pair loop on the program's initial state, bench_law_speed's
    3D scene read from the data file, forces and torques dumped at full precision."""
    rolling = "bond/width" if law == "paper" else "off"
    return scene_header(dimension=3, boundary="p p p") + "\n".join([
        f"read_data {data}",
        "neighbor 2e-4 bin", "neigh_modify delay 0", "timestep 2e-7",
        f"fix p_kn all property/global kn peratomtypepair 1 {KN}",
        f"fix p_kt all property/global kt peratomtypepair 1 {KN / 4}",
        f"fix p_gn all property/global gamman peratomtypepair 1 {gamma_n!r}",
        f"fix p_gt all property/global gammat peratomtypepair 1 {gamma_t!r}",
        "fix p_mu all property/global coefficientFriction peratomtypepair 1 0.5",
        "fix p_tmu all property/global bondTensileStrength peratomtypepair 1 100",
        "fix p_cmu all property/global bondShearStrength peratomtypepair 1 50",
        "fix p_b all property/global rollingWidthRatio peratomtypepair 1 0.1",
        f"pair_style gran model hooke/stiffness tangential bond/history cohesion bond/linear "
        f"rolling_friction {rolling}", "pair_coeff * *",
        "fix integrate all nve/sphere",
        "form_bonds", "compute bs all bond/stats",
        "thermo_style custom step atoms ke c_bs[1] c_bs[6]",
        "dump forces all custom 1 forces.dump id fx fy fz tqx tqy tqz",
        'dump_modify forces sort id format "%d %.17g %.17g %.17g %.17g %.17g %.17g"',
        "run 1",
    ]) + "\n"


def liggghts_check(binary, liggghts, law, workdir):
    """Largest difference of one step's per-atom forces (torques), the program's against our
    LIGGGHTS build's, over kn*overlap (kn*overlap*r). Two sets of atoms: those on a low face of
    the box (index 0 along an axis) and the others. A bond across the periodic boundary is
    evaluated once here, with the ghost x_j + L; LIGGGHTS (newton off) evaluates it on both
    sides, for the low-face atom j with its own image x_i - L, which rounds differently: up
    to half an ulp of L in each of an atom's (at most 3) crossing bonds' separations, so
    there the two agree to 3 ulp(L) / (2 overlap) and no closer (the block's own rounding)."""
    workdir.mkdir(parents=True, exist_ok=True)
    ours = run(binary, law, "--steps", 1, "--write-data", "block.data", "--dump-forces", "forces.txt",
               cwd=workdir)
    lig = harness.run(liggghts_scene(law, "block.data", ours["gamma_n"], ours["gamma_t"]), workdir,
                      binary=liggghts)
    intact, formed = lig.last_thermo()["bs[1]"][-1], lig.last_thermo()["bs[6]"][-1]
    if not intact == formed == ours["bonds"]:
        raise SystemExit(f"{workdir}: LIGGGHTS has {intact} bonds intact of {formed}, the program {ours['bonds']}")
    frame = [f for f in read_dump(workdir / "forces.dump") if f["timestep"] == 1][-1]
    table = np.loadtxt(workdir / "forces.txt", skiprows=1)
    table = table[np.argsort(table[:, 0])]
    ids = table[:, 0].astype(int)
    if not np.array_equal(ids, frame["id"].astype(int)):
        raise SystemExit(f"{workdir}: the atom ids of the two runs differ")
    force = np.abs(table[:, 1:4] - np.column_stack([frame[f"f{a}"] for a in "xyz"])).max(axis=1) / (KN * OVERLAP)
    torque = np.abs(table[:, 4:7] - np.column_stack([frame[f"tq{a}"] for a in "xyz"])).max(axis=1) \
        / (KN * OVERLAP * RADIUS)
    n = N_SIDE
    index = ids - 1  # bond_list_floor's atom order: x fastest, then y, then z
    low_face = (index % n == 0) | (index // n % n == 0) | (index // (n * n) == 0)
    image_rounding = 3 * float(np.spacing(n * ours["lattice_spacing"])) / (2 * OVERLAP)
    result = {
        "largest_force_difference_relative": float(force[~low_face].max()),
        "largest_torque_difference_relative": float(torque[~low_face].max()),
        "low_faces_largest_force_difference_relative": float(force[low_face].max()),
        "low_faces_largest_torque_difference_relative": float(torque[low_face].max()),
        "low_faces_image_rounding_bound": image_rounding,
        # the compared values' own size: net forces of a nearly symmetric block, torques
        # mostly of the tangential damping (the rolling spring's a hundredth of them)
        "largest_net_force_relative": float(np.abs(table[:, 1:4]).max()) / (KN * OVERLAP),
        "largest_torque_difference_over_largest_torque":
            float(torque[~low_face].max() * KN * OVERLAP * RADIUS / np.abs(table[:, 4:7]).max()),
    }
    require(result["largest_force_difference_relative"], LIGGGHTS_TOLERANCE, f"{law}: force against LIGGGHTS")
    require(result["largest_torque_difference_relative"], LIGGGHTS_TOLERANCE, f"{law}: torque against LIGGGHTS")
    require(result["largest_torque_difference_over_largest_torque"], LIGGGHTS_TOLERANCE,
            f"{law}: torque against LIGGGHTS, over the largest torque")
    require(result["low_faces_largest_force_difference_relative"], image_rounding,
            f"{law}: low faces' force against LIGGGHTS")
    require(result["low_faces_largest_torque_difference_relative"], image_rounding,
            f"{law}: low faces' torque against LIGGGHTS")
    return result


def implied(floor_per_bond, bonds, atoms, liggghts):
    """What our LIGGGHTS loop would run with the bond list in place of its pair compute:
    instructions per particle-step, their ratio to stock plain's loop, and the loop-time
    ratio to stock plain between stock's time per instruction and our loop's today."""
    profile, speed = liggghts["profile"], liggghts["speed"]
    ours_loop = profile["instructions_per_particle_step"]
    ours_pair = profile["categories"]["pair_compute"]["per_particle_step"]
    stock_loop = liggghts["stock"]["instructions_per_particle_step"]
    loop = ours_loop - ours_pair + floor_per_bond * bonds / atoms
    ours_cost_per_instruction = speed["time_over_stock_plain"]["median"] / (ours_loop / stock_loop)
    return {"loop_instructions_per_particle_step": loop,
            "loop_instructions_over_stock_plain": loop / stock_loop,
            "loop_time_over_stock_plain": {"at_stock_time_per_instruction": loop / stock_loop,
                                           "at_our_loop_time_per_instruction_today":
                                               loop / stock_loop * ours_cost_per_instruction}}


def liggghts_figures(law):
    profile = json.loads((REPO / "bench/results/pair_path_profile.json").read_text())["runs"]["3d"]
    speed = json.loads((REPO / "bench/results/pair_path_speed.json").read_text())["runs"]["3d_np1"]
    name = LIGGGHTS_CONTESTANT[law]
    return {"profile": profile[name], "stock": profile["stock_debian"],
            "speed": speed["contestants"][name]}


def simulated_cache(first, second, bond_steps):
    """valgrind's simulated caches (its model of this machine's) over the whole step, per
    bond-step: the normalisation of bench_pair_loop_profile.py's per contact-step figures."""
    loop = {k: second[k] - first[k] for k in second}
    return {"D1 (reads + writes)": (loop["D1mr"] + loop["D1mw"]) / bond_steps,
            "last level (reads + writes)": (loop["DLmr"] + loop["DLmw"]) / bond_steps,
            "data reads + writes": (loop["Dr"] + loop["Dw"]) / bond_steps}


def liggghts_cache(law):
    """The same figures of LIGGGHTS' whole time loop on the block, stock plain and ours
    (pair_loop_profile.json, recorded at 86ad114: our loop before its lean intact-bond path)."""
    runs = json.loads((REPO / "bench/results/pair_loop_profile.json").read_text())["runs"]["3d"]
    return {name: runs[name]["simulated_cache_misses_per_contact_step"]
            for name in ("stock_debian", LIGGGHTS_CONTESTANT[law])}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, default=50, help="the counted runs take this and twice this many steps")
    ap.add_argument("--build-dir", type=Path, default=Path(os.environ.get("SLAKING_BUILD_DIR", REPO / "build")))
    ap.add_argument("--liggghts-check", action="store_true",
                    help="also compare one step's per-atom forces with our LIGGGHTS build (--build-dir/liggghts)")
    ap.add_argument("--cache-sim", action="store_true",
                    help="also valgrind's simulated D1 and last-level misses (slower; the same instruction counts)")
    ap.add_argument("--out", default="bond_list_floor")
    args = ap.parse_args()
    harness.ensure_bench_tool("valgrind")
    binary = build(args.build_dir.resolve())

    record = {"benchmark": __doc__.split("\n")[0], "date": datetime.now(timezone.utc).isoformat(timespec="seconds"),
              "machine": platform.node(), "steps": [args.steps, 2 * args.steps], "laws": {}}
    with tempfile.TemporaryDirectory() as tmp:
        for law in LAWS:
            checks, moving = physics_checks(binary, law)
            if args.liggghts_check:
                checks["against_liggghts_one_step"] = liggghts_check(
                    binary, args.build_dir.resolve() / "liggghts", law, Path(tmp) / f"liggghts_{law}")
            (t1, b1, p1, e1), (t2, b2, p2, e2) = (counted(binary, law, n, Path(tmp), args.cache_sim)
                                                  for n in (args.steps, 2 * args.steps))
            bonds, atoms = moving["bonds"], moving["atoms"]
            per_bond = (b2 - b1) / (args.steps * bonds)
            parts = {name: (p2[name] - p1[name]) / (args.steps * bonds) for name in p2}
            per_particle = (t2 - t1) / (args.steps * atoms)
            lig = liggghts_figures(law)
            record["laws"][law] = {
                "atoms": atoms, "bonds": bonds, "ghosts": moving["ghosts"], "checks": checks,
                "bond_loop_per_bond_step": per_bond,
                # by source line; what no line of the loop and its kernels holds is unattributed
                "bond_loop_parts_per_bond_step": {**parts, "unattributed": per_bond - sum(parts.values())},
                "whole_step_per_particle_step": per_particle,
                "rest_of_step_per_particle_step": per_particle - per_bond * bonds / atoms,
                "liggghts_pair_compute_per_contact_step": lig["profile"]["pair_compute_per_contact_step"],
                "stock_plain_pair_compute_per_contact_step": lig["stock"]["pair_compute_per_contact_step"],
                "bond_loop_over_liggghts_pair_compute": per_bond / lig["profile"]["pair_compute_per_contact_step"],
                "bond_loop_over_stock_plain_pair_compute": per_bond / lig["stock"]["pair_compute_per_contact_step"],
                "implied_liggghts_loop": implied(per_bond, bonds, atoms, lig),
            }
            if args.cache_sim:
                record["laws"][law]["simulated_cache_per_bond_step"] = simulated_cache(e1, e2, args.steps * bonds)
                record["laws"][law]["liggghts_simulated_cache_per_contact_step"] = liggghts_cache(law)
            print(f"[{law}] {per_bond:.1f} instructions per bond-step, {per_particle:.1f} per particle-step",
                  flush=True)

    print("\n| law | bond list, per bond-step | our LIGGGHTS loop, per contact-step | ratio | stock plain's "
          "pair compute | implied loop instructions over stock | implied loop time over stock |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for law, r in record["laws"].items():
        t = r["implied_liggghts_loop"]["loop_time_over_stock_plain"]
        print(f"| {law} | {r['bond_loop_per_bond_step']:.0f} | {r['liggghts_pair_compute_per_contact_step']:.0f} | "
              f"{r['bond_loop_over_liggghts_pair_compute']:.2f} | {r['stock_plain_pair_compute_per_contact_step']:.0f} | "
              f"{r['implied_liggghts_loop']['loop_instructions_over_stock_plain']:.2f} | "
              f"{t['at_stock_time_per_instruction']:.2f}-{t['at_our_loop_time_per_instruction_today']:.2f} |")
    names = list(next(iter(record["laws"].values()))["bond_loop_parts_per_bond_step"])
    print("\nthe bond loop's parts, instructions per bond-step\n")
    print("| law | " + " | ".join(names) + " |")
    print("| --- " * (len(names) + 1) + "|")
    for law, r in record["laws"].items():
        print(f"| {law} | " + " | ".join(f"{r['bond_loop_parts_per_bond_step'][n]:.0f}" for n in names) + " |")
    out = REPO / "bench" / "results" / f"{args.out}.json"
    out.write_text(json.dumps(record, indent=2) + "\n")
    print(f"\nwritten to {out}")


if __name__ == "__main__":
    main()
