"""Where LIGGGHTS 3.8's pair loop spends its instructions, against LAMMPS (issue 25, item 1).

    /usr/bin/python3 bench/bench_pair_loop_profile.py [--steps 50] [--dims 3d 2d]
        [--only NAME ...] [--cache-sim] [--top 25] [--out pair_loop_profile]

Counts, not times: each contestant runs under valgrind --tool=callgrind for --steps and for
2 x --steps steps; the difference of the two runs, over steps x atoms, is the time loop alone
(start-up and the first neighbour build cancel). That holds for the total and for every
function's inclusive count (callgrind_annotate --inclusive=yes), so the shares below are
shares of the time loop. Counts do not depend on the machine's load; times do (see
bench_law_speed.py for loop-time ratios).

Scenes are bench_law_speed.py's, at rest for every contestant:
  3d: the periodic simple-cubic block, 25^3 = 15,625 spheres, d 2 mm, overlap 1e-4 d,
      kn 1e7 N/m, kt 2.5e6 N/m, dt 2e-7 s, 46,875 contacts; contestants Debian stock
      /usr/bin/liggghts 'hooke/stiffness tangential history', ours with the bond without
      rolling, ours with the paper's law (bond + rolling bond/width), each on our bonded pair
      loop (the default) and on LIGGGHTS' own ('pair_loop stock', *_stock_loop), and Debian LAMMPS
      (/usr/bin/lmp) 'pair_style gran/hooke/history' on the same block, same springs, damping
      and friction, 'newton off' as our scenes;
  2d: the dense 10,531-disk specimen at rest between walls (stock and the paper's law on both
      loops), for
      the 3D-against-2D question: instructions per contact-step of the pair loop.
Neighbour settings: 'neighbor 0.1 d bin', 'neigh_modify delay 0' for every contestant; our law
registers contact_distance_factor 1.05 itself, stock and LAMMPS use 1.0 (no neighbour list
is rebuilt in these runs: nothing moves).

Categories (CATEGORIES, regular expressions on demangled names): the time loop's parts are
the inclusive counts of the functions Verlet::run calls (pair compute, neighbour decide and
build, comm, the fixes through Modify, force_clear; 'rest' is the loop minus these). The
pair compute's parts are the calls its force loop makes (read from the callgrind file's call
records): the normal, tangential, cohesion (our bond law is bonded_intersect) and rolling
models, the set-up classes, contact history, unnamed (symbol-less) helpers; 'pair_inline' is
what the loop runs itself. Neither binary has debug information and both are -O2/-O3: what
the compiler inlined (the SurfacesIntersectData/ForceData set-up, the history lookups and
copies, in ours most model code) has no count of its own and is inside pair_inline.
--cache-sim adds valgrind's simulated caches: data accesses and D1 and last-level misses per
contact-step of the time loop (a model of this machine's caches, no hardware counter).
Results: bench/results/<out>.json, and a Markdown table on stdout.
"""
import argparse
import json
import platform
import re
import subprocess
import tempfile
from datetime import datetime, timezone
from pathlib import Path

from slaking_tools import harness
from slaking_tools.bench import bench_law_speed as law_speed
from slaking_tools.bench.packings import specimen
from slaking_tools.logs import last_loop_time
from slaking_tools.paths import REPO

LAMMPS_BINARY = Path("/usr/bin/lmp")

# (category, regular expression on the demangled name). A category's count is the sum of
# the inclusive counts of the functions it matches; the patterns name functions that do not
# call one another (the callers Verlet::run and PairGran's compute_force), so nothing is
# counted twice. Anchored: "non-virtual thunk to ..." wrappers are left out.
PAIR_PARTS = [  # matched on the calls the pair's force loop makes (see calls_from_pair)
    ("normal_model", r"called by the pair loop: LIGGGHTS::ContactModels::NormalModel<\d+>::surfacesIntersect\("),
    ("tangential_model", r"called by the pair loop: LIGGGHTS::ContactModels::TangentialModel<\d+>::surfacesIntersect\("),
    ("cohesion_model", r"called by the pair loop: (void )?LIGGGHTS::ContactModels::CohesionModel<\d+>::(surfacesIntersect|bonded_intersect)"),
    ("rolling_model", r"called by the pair loop: LIGGGHTS::ContactModels::RollingModel<\d+>::surfacesIntersect\("),
    ("pair_setup", r"called by the pair loop: LIGGGHTS::ContactModels::(SurfacesIntersectData|ForceData|SurfaceModel<\d+>)::"),
    ("history", r"^called by the pair loop: (LAMMPS_NS::FixContactHistory\w*::|LAMMPS_NS::PairGran::)"),
    ("unnamed_local", r"called by the pair loop: 0x[0-9a-f]+$"),
]
LOOP_PARTS = [
    ("pair_compute", r"^LAMMPS_NS::PairGran::compute\(|^LAMMPS_NS::PairGranHookeHistory::compute\("),
    ("neighbor", r"^LAMMPS_NS::Neighbor::(decide|build)\("),
    ("comm", r"^LAMMPS_NS::Comm\w*::(forward_comm|reverse_comm|exchange|borders)\("),
    ("fixes", r"^LAMMPS_NS::Modify::(initial_integrate|post_integrate|pre_exchange|pre_neighbor|pre_force|"
              r"post_force|final_integrate|end_of_step)\("),
    ("force_clear", r"^LAMMPS_NS::Verlet::force_clear\("),
]
CATEGORIES = LOOP_PARTS + PAIR_PARTS

LINE = re.compile(r"^\s*([0-9,]+)\s+\(\s*[0-9.]+%\)\s+(\S[^:]*):(.*?)(\s+\[[^\]]*\])?\s*$")


def lammps_block(steps):
    """The 3D block of bench_law_speed in LAMMPS' gran/hooke/history: the same lattice,
    springs, damping (gamma times m_eff, as LIGGGHTS' hooke/stiffness) and friction."""
    d, kn = law_speed.D["3d"], law_speed.KN["3d"]
    m_star = law_speed.mass("3d", d) / 2
    gn = 2 * 0.05 * (kn / m_star) ** 0.5
    gt = 2 * 0.05 * (kn / 4 / m_star) ** 0.5
    a = d * (1 - 1e-4)
    n = law_speed.N3D
    return "\n".join([
        "units si", "atom_style sphere", "atom_modify map array", "dimension 3", "boundary p p p",
        "newton off", "comm_modify vel yes",
        f"lattice sc {a!r} origin 0.5 0.5 0.5", f"region box block 0 {n} 0 {n} 0 {n} units lattice",
        "create_box 1 box", "create_atoms 1 box", f"set group all diameter {d!r}",
        f"set group all density {law_speed.RHO}",
        f"neighbor {0.1 * d!r} bin", "neigh_modify delay 0", f"timestep {law_speed.DT['3d']}",
        f"pair_style gran/hooke/history {kn!r} {kn / 4!r} {gn!r} {gt!r} 0.5 1", "pair_coeff * *",
        "fix integrate all nve/sphere",
        "compute touching all contact/atom", "compute pairs all reduce sum c_touching",
        "thermo_style custom step atoms ke c_pairs", f"thermo {steps}", f"run {steps}",
    ]) + "\n"


def contestants(dim, data, steps):
    s = lambda law, bonds=False: law_speed.scene(dim, data, steps, law, bonds)  # noqa: E731
    old = lambda text: law_speed.with_loop(text, "stock")  # noqa: E731
    c = {"stock_debian": dict(text=s("stock"), binary=harness.STOCK_BINARY)}
    bitwise = lambda text: law_speed.with_loop(text, "bitwise")  # noqa: E731
    if dim == "3d":
        c["bond_intact"] = dict(text=s("bond", True), binary=harness.OUR_BINARY)
        c["bond_intact_bitwise_loop"] = dict(text=bitwise(s("bond", True)), binary=harness.OUR_BINARY)
        c["bond_intact_stock_loop"] = dict(text=old(s("bond", True)), binary=harness.OUR_BINARY)
    c["paper_intact"] = dict(text=s("paper", True), binary=harness.OUR_BINARY)
    c["paper_intact_bitwise_loop"] = dict(text=bitwise(s("paper", True)), binary=harness.OUR_BINARY)
    c["paper_intact_stock_loop"] = dict(text=old(s("paper", True)), binary=harness.OUR_BINARY)
    if dim == "3d":
        c["lammps_gran_hooke_history"] = dict(text=lammps_block(steps), binary=LAMMPS_BINARY)
    return c


def inclusive_counts(cg_out):
    """(program total, {(function name, its object file): inclusive instructions})."""
    text = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", "--show=Ir", "--sort=Ir",
                           str(cg_out)],
                          text=True, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, check=True).stdout
    total = int(re.search(r"([0-9,]+) \(100.0%\)\s+PROGRAM TOTALS", text).group(1).replace(",", ""))
    funcs = {}
    for line in text.splitlines():
        m = LINE.match(line)
        if m and "PROGRAM TOTALS" not in line:
            key = (m.group(3).strip(), (m.group(4) or "").strip(" []"))
            funcs[key] = funcs.get(key, 0) + int(m.group(1).replace(",", ""))
    return total, funcs


PAIR_COMPUTE_FORCE = re.compile(r"^LIGGGHTS::PairStyles::Granular<.*>::compute_force\(|"
                                r"^LIGGGHTS::PairStyles::BondedPairLoop<.*>::compute_force\(|"
                                r"^LAMMPS_NS::PairGranHookeHistory::compute\(")


def calls_from_pair(cg_out):
    """{callee name: inclusive instructions of the calls the pair's force loop makes to it},
    read from the callgrind file itself (its cfn=/calls= records under the caller's fn=)."""
    names, caller, callee, calls = {}, None, None, {}
    expect_call_cost = False

    def name_of(field):
        m = re.match(r"\((\d+)\)(?: (.*))?", field)
        if not m:
            return field
        if m.group(2) is not None:
            names[m.group(1)] = m.group(2)
        return names[m.group(1)]

    for line in Path(cg_out).read_text(errors="replace").splitlines():
        if expect_call_cost:
            expect_call_cost = False
            if caller and PAIR_COMPUTE_FORCE.search(caller):
                calls[callee] = calls.get(callee, 0) + int(line.split()[1])
        elif line.startswith("fn="):
            caller = name_of(line[3:])
        elif line.startswith("cfn="):
            callee = name_of(line[4:])
        elif line.startswith("calls="):
            expect_call_cost = True
    return calls


def event_totals(cg_out):
    """{event: the whole program's count} from the callgrind file's events: and totals: lines."""
    events, totals = None, None
    for line in Path(cg_out).read_text(errors="replace").splitlines():
        if line.startswith("events:"):
            events = line.split()[1:]
        elif line.startswith(("totals:", "summary:")):
            totals = [int(x) for x in line.split()[1:]]
    return dict(zip(events, totals))


def run_counted(c, workdir, steps, cache_sim=False):
    """Callgrind counts of one contestant run for `steps` steps: (total, funcs, atoms, pairs,
    event totals)."""
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "in.test").write_text(c["text"])
    cmd = ["valgrind", "--tool=callgrind", "--callgrind-out-file=cg.out"] + (["--cache-sim=yes"] if cache_sim else []) \
        + [str(c["binary"]), "-echo", "screen", "-in", "in.test"]
    proc = subprocess.run(cmd, cwd=workdir, env=harness.mpi_environment(), text=True, errors="replace",
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, timeout=7200)
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} exited {proc.returncode} in {workdir}:\n{proc.stdout[-3000:]}")
    atoms = last_loop_time(proc.stdout).atoms
    thermo = harness.parse_thermo(proc.stdout)[-1]
    pairs = int(thermo["pairs" if "pairs" in thermo else "c_pairs"][-1] / 2)  # LIGGGHTS drops the c_
    if c["text"].count("form_bonds"):
        intact, formed = thermo["bs[1]"][-1], thermo["bs[6]"][-1]
        if not intact == formed > 0:
            raise SystemExit(f"{workdir}: {intact} bonds intact of {formed} formed: not all intact")
    total, funcs = inclusive_counts(workdir / "cg.out")
    for callee, ir in calls_from_pair(workdir / "cg.out").items():
        funcs[("called by the pair loop: " + callee, "")] = ir
    return total, funcs, atoms, pairs, event_totals(workdir / "cg.out")


def categorize(loop_funcs, loop_total):
    """category -> (instructions of the time loop, the functions that hold them);
    pair_inline is what the pair compute runs itself, outside the calls its force loop makes
    (unnamed_local: functions without a symbol, e.g. LIGGGHTS' file-local helpers)."""
    out = {}
    for cat, pattern in CATEGORIES:
        names = [n for n in loop_funcs if re.search(pattern, n[0])]
        out[cat] = (sum(loop_funcs[n] for n in names), [n[0] for n in names])
    out["pair_inline"] = (out["pair_compute"][0] - sum(out[c][0] for c, _ in PAIR_PARTS),
                          ["pair_compute minus its named calls"])
    out["rest"] = (loop_total - sum(out[c][0] for c, _ in LOOP_PARTS), ["time loop minus the above"])
    return out


def profile(dim, data, name, tmp, steps, top, cache_sim):
    runs = [run_counted(contestants(dim, data, n)[name], Path(tmp) / f"{dim}_{name}_{n}", n, cache_sim)
            for n in (steps, 2 * steps)]
    (t1, f1, atoms, pairs, e1), (t2, f2, _, _, e2) = runs
    per = steps * atoms
    loop_total = t2 - t1
    loop_funcs = {k: v - f1.get(k, 0) for k, v in f2.items() if v - f1.get(k, 0) > 0}
    cats = categorize(loop_funcs, loop_total)
    result = {
        "atoms": atoms, "pairs_in_contact": pairs, "steps": [steps, 2 * steps],
        "instructions_per_particle_step": loop_total / per,
        "pair_compute_per_contact_step": cats["pair_compute"][0] / (steps * pairs) if pairs else None,
        "categories": {k: {"per_particle_step": v[0] / per, "share_of_loop": v[0] / loop_total, "functions": v[1]}
                       for k, v in cats.items()},
    }
    if cache_sim:
        # the simulated caches (valgrind's model of this machine's), misses of the time loop
        loop = {k: e2[k] - e1[k] for k in e2}
        result["simulated_cache_misses_per_contact_step"] = {
            "D1 (reads + writes)": (loop["D1mr"] + loop["D1mw"]) / (steps * pairs),
            "last level (reads + writes)": (loop["DLmr"] + loop["DLmw"]) / (steps * pairs),
            "data reads + writes": (loop["Dr"] + loop["Dw"]) / (steps * pairs)}
    if top:
        ranked = sorted(loop_funcs.items(), key=lambda kv: -kv[1])[:top]
        result["top_inclusive"] = [{"function": k[0], "object": k[1], "per_particle_step": v / per}
                                   for k, v in ranked]
    print(f"[{dim} {name}] {result['instructions_per_particle_step']:.0f} instructions per particle-step, "
          f"{pairs} pairs in contact", flush=True)
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, default=50, help="the runs take this and twice this many steps")
    ap.add_argument("--dims", nargs="+", default=["3d", "2d"])
    ap.add_argument("--only", nargs="+", help="these contestants only")
    ap.add_argument("--cache-sim", action="store_true",
                    help="also valgrind's simulated D1 and last-level misses (slower; same instruction counts)")
    ap.add_argument("--top", type=int, default=25, help="record the N largest inclusive functions")
    ap.add_argument("--specimens", default=str(Path.home() / ".cache" / "slaking-dem" / "bench"))
    ap.add_argument("--out", default="pair_loop_profile")
    args = ap.parse_args()
    harness.ensure_bench_tool("valgrind")
    harness.ensure_bench_tool("lmp")

    record = {"benchmark": __doc__.split("\n")[0], "date": datetime.now(timezone.utc).isoformat(timespec="seconds"),
              "machine": platform.node(), "steps": args.steps,
              "settings": {"all": "neighbor 0.1 d bin, neigh_modify delay 0, newton off",
                           "stock and LAMMPS": "contact distance 1.0 (default)",
                           "ours": "contact_distance_factor registered by the law (1.05)"},
              "categories": dict(CATEGORIES), "runs": {}}
    with tempfile.TemporaryDirectory() as tmp:
        for dim in args.dims:
            data = specimen("2d", args.specimens) if dim == "2d" else None
            for name in contestants(dim, data, args.steps):
                if args.only and name not in args.only:
                    continue
                record["runs"].setdefault(dim, {})[name] = profile(dim, data, name, tmp, args.steps, args.top,
                                                                   args.cache_sim)
    cats = [c for c, _ in LOOP_PARTS] + ["rest"] + [c for c, _ in PAIR_PARTS] + ["pair_inline"]
    for dim, runs in record["runs"].items():
        print(f"\n{dim}: instructions per particle-step of the time loop, and inclusive shares\n")
        print("| contestant | per particle-step | pair compute per contact-step | " + " | ".join(cats) + " |")
        print("| --- " * (len(cats) + 3) + "|")
        for name, r in runs.items():
            per_contact = r["pair_compute_per_contact_step"]
            print(f"| {name} | {r['instructions_per_particle_step']:.0f} | "
                  f"{'-' if per_contact is None else f'{per_contact:.0f}'} | "
                  + " | ".join(f"{100 * r['categories'][c]['share_of_loop']:.1f} %" for c in cats) + " |")
        for name, r in runs.items():
            if "simulated_cache_misses_per_contact_step" in r:
                print(f"{name}: per contact-step, " + ", ".join(
                    f"{k} {v:.2f}" for k, v in r["simulated_cache_misses_per_contact_step"].items()))
    out = REPO / "bench" / "results" / f"{args.out}.json"
    out.write_text(json.dumps(record, indent=2) + "\n")
    print(f"\nwritten to {out}")


if __name__ == "__main__":
    main()
