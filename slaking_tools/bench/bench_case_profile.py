"""Case-level costs of the 2D slaking case and the 3D core box, end to end (issue 25, item 3).

    /usr/bin/python3 bench/bench_case_profile.py [--cases slaking2d corebox3d] [--ranks 1 2]
        [--window 20000] [--perf] [--callgrind-steps 0] [--pair-loop bonded|walk|bitwise|stock]
        [--workdir DIR] [--out case_profile]

Each case runs its own input script (`input-scripts/<case>/in.<case>`, unchanged but for a
`modify_timing on` line in front, which makes LIGGGHTS time every fix) with the settings of
its reduced variant:
  slaking2d: the paper's 100 x 100 mm specimen (10,531 disks, seed 1), t_mu 50 N, S = 20,
      ramp 0.5 s, the paper's model and the fragments' measures, as run_reduced.sh runs it;
  corebox3d: the reduced core D 20 x L 100 mm (1,315 spheres, 3 mm, seed 1), S = 20,
      bond_gap_tolerance 1.5e-4 m, as its README runs it.
A window of --window steps around the first swelling-to-shrinking change (slaking2d: steps
190,000-210,000; the change at 200,000; corebox3d: 240,000-260,000, the change at 250,000)
is profiled: both the end of the swelling and the start of the shrinking, with one snapshot
(dumps, VTK, fragments) at the change, as the whole run has one every 200,000 (125,000)
steps. The state at the window's start is one serial run from the start, kept in --workdir
(a checkpoint of the case's own checkpoint loop) and reused; every window resumes from it,
on 1 and on 2 ranks (`processors * * 1` and `1 1 *`, the scripts' defaults).

Per window: LIGGGHTS' own breakdown (Pair, Neigh, Comm, Output, Modify, Other, and each
fix's time), the neighbour-list builds, the loop time, particle-steps per core-second, and
the machine's load (1-minute load average before and after; 2 cores). --perf records the same
window under `perf record` (all ranks) and reports the top symbols (`perf report
--no-children --sort symbol`) and their sum by CATEGORIES. --callgrind-steps N counts
instructions of the time loop serially (valgrind --tool=callgrind, a run of N steps
subtracted from one of 2N, both resumed from the window's start): instructions per
particle-step by CATEGORIES, the figure that does not depend on the load.
--pair-loop runs the windows on that pair loop of the bonded law (docs/pair_loop.txt): a copy
of the case's contact file with the keyword, beside the run folder; the window's start state
is the default loop's either way, so that loops compare from the same state.
Results: bench/results/<out>.json and Markdown tables on stdout.
"""
import argparse
import json
import os
import platform
import re
import shutil
import subprocess
import sys
from datetime import datetime, timezone
from pathlib import Path

from slaking_tools import harness
from slaking_tools.bench.packings import specimen
from slaking_tools.logs import last_loop_time
from slaking_tools.mpi import mpi_environment, mpirun_prefix
from slaking_tools.paths import OUR_BINARY, REPO

CASES = {
    "slaking2d": {
        "script": "input-scripts/slaking2d/in.slaking2d",
        "vars": {"t_mu": 50, "speedup": 20, "ramp": 0.5, "thermo_every": 20000,
                 "contact_file": "../common/contact_bond.in",
                 "swell_file": "../common/swell_fix.in",
                 "measures_file": "../common/fragments_slaking.in"},
        "window_start": 190000,
    },
    "corebox3d": {
        "script": "input-scripts/corebox3d/in.corebox3d",
        "vars": {"core_radius": 0.01, "core_length": 0.1, "d_mean": 3e-3, "speedup": 20,
                 "bond_gap_tolerance": 1.5e-4},
        "window_start": 240000,
    },
}

# (category, regular expression on the demangled symbol); the first match wins. Symbols
# of no category are 'other'.
CATEGORIES = [
    ("fix wall/gran", r"FixWallGran|MeshModule|TriMesh|FixMesh|MultiNodeMesh|Primitive|Walls::|"
                      r"FixContactHistoryMesh|FixNeighlistMesh"),
    ("pair: bond law, touching (bonded_intersect)", r"bonded_intersect"),
    ("pair: bond law, at a gap (bonded_close)", r"bonded_close"),
    ("pair: bond law, other", r"CohesionModel|BondStep|bond_step"),
    ("pair: rolling", r"Rolling|rolling"),
    ("pair: normal, tangential, surface", r"NormalModel|TangentialModel|SurfaceModel"),
    ("pair: loop", r"PairGran|compute_force|ContactModel|Granular"),
    ("neighbour decide", r"^Neighbor::(decide|check_distance)"),
    ("neighbour build", r"^Neighbor::|NPair|NBin|half_bin|granular_bin|bin_atoms|coord2bin"),
    ("comm: pack, unpack", r"^Comm::|AtomVec\w*::(pack|unpack)|FixPropertyAtom::(pack|unpack)"),
    ("comm: MPI library", r"^(mca_|ompi_|opal_|PMPI_|MPI_|ucp_|uct_|ucs_|btl_|pmix)"),
    ("fix nve/sphere", r"FixNVESphere"),
    ("fix swell/shrink", r"FixSwellShrink|SkinGuard|SwellSchedule"),
    ("fix gravity", r"FixGravity"),
    ("fix enforce2d", r"FixEnforce2D"),
    ("fix check/timestep/linear", r"FixCheckTimestepLinear"),
    ("computes, output", r"Compute\w*::|Dump\w*::|Thermo::|Output::|FixAveTime|fragment|vtk"),
    ("force_clear, integrate loop", r"force_clear|Verlet::"),
    ("memory, libc", r"^(__memset|__memcpy|memset|memcpy|_int_malloc|malloc|free|__libc)"),
]
LOAD_NOTE = ("load_average_1min: the machine's 1-minute load average before and after each "
             "window (2 cores): under load the 2-rank times are mostly waiting")
BREAKDOWN = re.compile(r"^(Pair|Neigh|Comm|Outpt|Modfy|Other)\s+time \(%\) = (\S+) \((\S+)\)",
                       re.MULTILINE)
FIX_TIME = re.compile(r"^Fix (\S+) (\S+) time \(%\) = (\S+) \((\S+)\)", re.MULTILINE)
NEIGH_BUILDS = re.compile(r"^Neighbor list builds = (\d+)", re.MULTILINE)
FORCED = re.compile(r"forced (\d+) neighbour list rebuilds in this run")


def category(symbol, kernel=False, dso=""):
    """The CATEGORIES name of a demangled symbol (namespaces LAMMPS_NS, LIGGGHTS dropped);
    kernel samples are 'kernel', unnamed ones in an MPI library 'comm: MPI library'."""
    if kernel:
        return "kernel"
    if re.match(r"(libmpi|libopen-|mca_|libpmix|libucp|libuct|libucs|libevent)", dso):
        return "comm: MPI library"
    symbol = re.sub(r"^(LAMMPS_NS|LIGGGHTS)::", "", symbol)
    for name, pattern in CATEGORIES:
        if re.search(pattern, symbol):
            return name
    return "other"


def load_average():
    return os.getloadavg()[0]


def case_folder(name, workdir, specimens):
    """The case's run folder: its script, specimen (and STL), `common` linked."""
    folder = Path(workdir) / name
    (folder / "run").mkdir(parents=True, exist_ok=True)
    link = folder / "common"
    if not link.exists():
        link.symlink_to(REPO / "input-scripts" / "common")
    run = folder / "run"
    text = (REPO / CASES[name]["script"]).read_text()
    (run / "in.case").write_text("modify_timing on\n" + text)
    if not (run / "specimen.data").exists():
        if name == "slaking2d":
            shutil.copy(specimen("2d", specimens), run / "specimen.data")
        else:
            spec = Path(specimens) / "corebox3d_reduced"
            if not (spec / "specimen.data").exists():
                subprocess.run([sys.executable, str(REPO / "input-scripts/specimen/prepare_specimen.py"),
                                "cylinder3d", "--diameter", "0.02", "--length", "0.1", "--d-mean",
                                "3e-3", "--seed", "1", "--workdir", str(spec), "--liggghts",
                                str(OUR_BINARY)], check=True, stdout=subprocess.DEVNULL)
            shutil.copy(spec / "specimen.data", run / "specimen.data")
            subprocess.run([sys.executable, str(REPO / "input-scripts/corebox3d/make_core_box_stl.py"),
                            "--core-diameter", "0.02", "--core-length", "0.1"], cwd=run,
                           check=True, stdout=subprocess.DEVNULL)
    return run


def liggghts_command(run, name, extra, nprocs=1, binary=OUR_BINARY):
    cmd = mpirun_prefix(nprocs) + [str(binary), "-in", "in.case", "-echo", "none"]
    for key, value in {**CASES[name]["vars"], **extra}.items():
        cmd += ["-var", str(key), str(value)]
    return cmd


def window_start_state(run, name, binary):
    """ckpt.start.restart: the state at the window's start, one serial run from the start."""
    state = run / "ckpt.start.restart"
    if state.exists():
        return state
    start = CASES[name]["window_start"]
    cmd = liggghts_command(run, name, {"checkpoint_every": start, "stop_after": start,
                                       "vtk": "no", "run_tag": "start"}, binary=binary)
    subprocess.run(["nice", "-n", "5"] + cmd + ["-log", "log.start"], cwd=run,
                   env=mpi_environment(), check=True, stdout=subprocess.DEVNULL)
    (run / "ckpt.1.restart").rename(state)
    return state


def window_vars(name, steps, tag, pair_loop=None):
    start = CASES[name]["window_start"]
    out = {"start": "resume", "restart_file": "ckpt.start.restart", "run_tag": tag,
           "checkpoint_every": steps, "stop_after": start + steps}
    if pair_loop:
        out["contact_file"] = f"../contact_bond_{pair_loop}.in"
    return out


def contact_file_on_loop(run, pair_loop):
    """../contact_bond_<loop>.in beside the run folder: the paper's contact file with
    'pair_loop <loop>' on its pair_style."""
    text = (REPO / "input-scripts/common/contact_bond.in").read_text()
    line = "            bond_gap_tolerance ${bond_gap_tolerance}\n"
    assert text.count(line) == 1, "contact_bond.in: the pair_style's last line moved"
    (run.parent / f"contact_bond_{pair_loop}.in").write_text(
        text.replace(line, line[:-1] + f" pair_loop {pair_loop}\n"))


def parse_window(log_text):
    loop = last_loop_time(log_text)
    tail = log_text[log_text.rfind("Loop time of"):]
    breakdown = {k: {"s": float(t), "percent": float(p)} for k, t, p in BREAKDOWN.findall(tail)}
    fixes = {f"{fid} ({style})": {"s": float(t), "percent": float(p)}
             for fid, style, t, p in FIX_TIME.findall(tail)}
    builds = NEIGH_BUILDS.findall(tail)
    forced = FORCED.findall(log_text)
    return {"loop_s": loop.seconds, "steps": loop.steps, "atoms": loop.atoms,
            "procs": loop.procs,
            "particle_steps_per_core_s": loop.atoms * loop.steps / loop.seconds / loop.procs,
            "breakdown": breakdown, "fixes": fixes,
            "neighbour_builds": int(builds[-1]) if builds else None,
            "forced_rebuilds": int(forced[-1]) if forced else None}


def perf_top(data, top):
    """The top symbols of a perf record (all processes) and the shares summed by category;
    a sample without a symbol counts by its library (the MPI plugins have none)."""
    report = subprocess.run(["perf", "report", "-i", str(data), "--no-children", "--sort",
                             "dso,symbol", "--stdio"], stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, text=True, check=True).stdout
    rows = []
    for line in report.splitlines():
        m = re.match(r"^\s+([\d.]+)%\s+(\S+)\s+\[([.k])\]\s+(.*?)[\s-]*$", line)
        if m:
            rows.append((float(m.group(1)), m.group(2), m.group(4), m.group(3) == "k"))
    by_category = {}
    for share, dso, symbol, kernel in rows:
        key = category(symbol, kernel, dso)
        by_category[key] = by_category.get(key, 0.) + share
    return {"top": [{"percent": s, "dso": d, "symbol": sym} for s, d, sym, _ in rows[:top]],
            "by_category": {k: round(v, 2) for k, v in
                            sorted(by_category.items(), key=lambda kv: -kv[1])}}


def run_window(run, name, nprocs, steps, perf, top, binary, pair_loop=None):
    tag = f"w{nprocs}"
    cmd = liggghts_command(run, name, window_vars(name, steps, tag, pair_loop), nprocs, binary)
    cmd += ["-log", f"log.{tag}"]
    if perf:
        cmd = ["perf", "record", "-F", "499", "-o", f"perf.{tag}.data", "--"] + cmd
    load_before = load_average()
    subprocess.run(["nice", "-n", "5"] + cmd, cwd=run, env=mpi_environment(), check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    result = parse_window((run / f"log.{tag}").read_text(errors="replace"))
    result["load_average_1min"] = [round(load_before, 2), round(load_average(), 2)]
    log = (run / f"log.{tag}").read_text(errors="replace")
    result["pair_loop"] = re.findall(r"pair_style gran: pair_loop (\w+)", log)[-1]
    if perf:
        result["perf"] = perf_top(run / f"perf.{tag}.data", top)
        (run / f"perf.{tag}.data").unlink()
    return result


def callgrind_counts(run, name, steps, binary, pair_loop=None):
    """Instructions per particle-step of the time loop by CATEGORIES (inclusive counts of
    the functions that match, exclusive of each other by construction: self counts)."""
    counts = {}
    for n in (steps, 2 * steps):
        out = run / f"cg.{n}.out"
        cmd = liggghts_command(run, name, window_vars(name, n, f"cg{n}", pair_loop), 1, binary)
        subprocess.run(["nice", "-n", "5", "valgrind", "--tool=callgrind",
                        f"--callgrind-out-file={out}"] + cmd + ["-log", f"log.cg{n}"], cwd=run,
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        text = subprocess.run(["callgrind_annotate", "--threshold=100", str(out)],
                              stdout=subprocess.PIPE, text=True, check=True).stdout
        total, per_category = 0, {}
        for line in text.splitlines():
            m = re.match(r"^\s*([\d,]+)\s+\(\s*[\d.]+%\)\s+(\S.*?)(?:\s+\[.*\])?$", line)
            if m and ":" in m.group(2):
                ir = int(m.group(1).replace(",", ""))
                symbol = m.group(2).split(":", 1)[1]
                key = category(symbol)
                per_category[key] = per_category.get(key, 0) + ir
            m = re.match(r"^\s*([\d,]+)\s+\(100.0%\)\s+PROGRAM TOTALS", line)
            if m:
                total = int(m.group(1).replace(",", ""))
        counts[n] = (total, per_category)
        out.unlink()
    atoms = last_loop_time((run / f"log.cg{steps}").read_text()).atoms
    norm = steps * atoms
    (t1, c1), (t2, c2) = counts[steps], counts[2 * steps]
    keys = set(c1) | set(c2)
    return {"steps": steps, "atoms": atoms,
            "instructions_per_particle_step": (t2 - t1) / norm,
            "by_category": dict(sorted(((k, (c2.get(k, 0) - c1.get(k, 0)) / norm) for k in keys),
                                       key=lambda kv: -kv[1]))}


def markdown(results):
    lines = []
    for name, case in results["cases"].items():
        lines.append(f"\n### {name}\n")
        lines.append("| ranks | loop s | particle-steps per core-s | Pair | Neigh | Comm | Output | "
                     "Modify | Other | neighbour builds | load |")
        lines.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        for ranks, w in case["windows"].items():
            b = {k: v["percent"] for k, v in w["breakdown"].items()}
            lines.append(f"| {ranks} | {w['loop_s']:.1f} | {w['particle_steps_per_core_s']:.3g} | "
                         + " | ".join(f"{b.get(k, 0.):.1f} %" for k in
                                      ("Pair", "Neigh", "Comm", "Outpt", "Modfy", "Other"))
                         + f" | {w['neighbour_builds']} | {w['load_average_1min']} |")
        for ranks, w in case["windows"].items():
            fixes = ", ".join(f"{k} {v['percent']:.1f} %" for k, v in w["fixes"].items()
                              if v["percent"] >= 0.1)
            lines.append(f"\n{ranks} rank(s), fixes: {fixes}")
            if "perf" in w:
                cats = ", ".join(f"{k} {v:.1f} %" for k, v in w["perf"]["by_category"].items())
                lines.append(f"perf by category: {cats}")
        if "callgrind" in case:
            cg = case["callgrind"]
            cats = ", ".join(f"{k} {v:.0f}" for k, v in cg["by_category"].items())
            lines.append(f"\ncallgrind: {cg['instructions_per_particle_step']:.0f} instructions "
                         f"per particle-step; {cats}")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("--cases", nargs="+", default=list(CASES), choices=list(CASES))
    ap.add_argument("--ranks", nargs="*", type=int, default=[1, 2],
                    help="ranks of the timed windows (none: only --callgrind-steps)")
    ap.add_argument("--window", type=int, default=20000, help="steps per window")
    ap.add_argument("--perf", action="store_true", help="perf record each window")
    ap.add_argument("--top", type=int, default=25, help="perf symbols kept per window")
    ap.add_argument("--callgrind-steps", type=int, default=0,
                    help="> 0: serial callgrind counts over this many steps (and twice as many)")
    ap.add_argument("--workdir", default="/tmp/bench_case_profile",
                    help="run folders and the window-start checkpoints (kept and reused)")
    ap.add_argument("--specimens", default=str(Path.home() / ".cache/slaking-dem/bench"))
    ap.add_argument("--binary", default=str(OUR_BINARY))
    ap.add_argument("--pair-loop", choices=["bonded", "walk", "bitwise", "stock"],
                    help="the windows on this pair loop (default: the case's, bonded)")
    ap.add_argument("--out", default="case_profile")
    args = ap.parse_args(argv)
    if args.perf:
        harness.ensure_bench_tool("perf")
    if args.callgrind_steps:
        harness.ensure_bench_tool("valgrind")
    binary = Path(args.binary)
    commit = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"],
                            stdout=subprocess.PIPE, text=True).stdout.strip()
    results = {"date": datetime.now(timezone.utc).isoformat(timespec="seconds"),
               "commit": commit, "machine": platform.node(), "cores": os.cpu_count(),
               "binary": str(binary), "window_steps": args.window,
               "pair_loop": args.pair_loop or "bonded (the default)", "cases": {}}
    for name in args.cases:
        run = case_folder(name, args.workdir, args.specimens)
        window_start_state(run, name, binary)
        if args.pair_loop:
            contact_file_on_loop(run, args.pair_loop)
        case = {"date": results["date"], "commit": commit, "load_note": LOAD_NOTE,
                "window": [CASES[name]["window_start"], CASES[name]["window_start"] + args.window],
                "settings": CASES[name]["vars"], "windows": {}}
        for nprocs in args.ranks:
            case["windows"][str(nprocs)] = run_window(run, name, nprocs, args.window, args.perf,
                                                      args.top, binary, args.pair_loop)
        if args.callgrind_steps:
            case["callgrind"] = callgrind_counts(run, name, args.callgrind_steps, binary,
                                                 args.pair_loop)
        results["cases"][name] = case
    out = REPO / "bench" / "results" / f"{args.out}.json"
    if out.exists():  # the cases not run now stay as they were recorded (each has its date)
        earlier = json.loads(out.read_text()).get("cases", {})
        results["cases"] = {**{k: v for k, v in earlier.items() if k not in results["cases"]},
                            **results["cases"]}
    out.write_text(json.dumps(results, indent=1) + "\n")
    print(markdown(results))
    print(f"\nwritten: {out}")
    return 0
