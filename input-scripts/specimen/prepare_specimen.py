#!/usr/bin/python3
"""Prepares a dense specimen end to end: loose packing, then LIGGGHTS compaction.

  /usr/bin/python3 prepare_specimen.py rect2d --width 0.1 --height 0.2 --seed 1 --workdir run
  /usr/bin/python3 prepare_specimen.py cylinder3d --scale 0.5 --d-mean 3e-3 --workdir run

Every option other than --workdir, --liggghts, --np and --var goes to loose_packing.py.
--var NAME VALUE (repeatable) overrides a parameter at the top of in.specimen2d/3d.
Writes into --workdir: loose.data/.vars, specimen.data, specimen.restart,
log.liggghts and specimen.json (count, porosity, mean diameter, wall time, inputs).
"""
import argparse
import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
sys.path.insert(0, str(REPO))  # slaking_tools
from slaking_tools.mpi import mpi_environment, mpirun_prefix  # noqa: E402

SCRIPT = {"rect2d": HERE / "in.specimen2d", "cylinder3d": HERE / "in.specimen3d"}


def restore_disk_density(path, density=2600.0):
    """Stock write_data writes rmass/(4/3 pi r^3) as the density even in 2D
    (atom_vec_sphere.cpp:1162-1164), so read_data would give disks the wrong mass.
    Rewrites the density column of the Atoms section to the disks' true density."""
    lines = path.read_text().splitlines(keepends=True)
    in_atoms = False
    for k, line in enumerate(lines):
        words = line.split()
        if words and words[0] in ("Atoms", "Velocities"):
            in_atoms = words[0] == "Atoms"
            continue
        if in_atoms and len(words) >= 7:
            words[3] = f"{density:.1f}"
            lines[k] = " ".join(words) + "\n"
    path.write_text("".join(lines))


def read_summary(path):
    """'specimen2d atoms N porosity P mean_diameter D pressure Q' -> dict."""
    words = path.read_text().split()
    values = dict(zip(words[1::2], words[2::2]))
    return {"particles": int(float(values["atoms"])), "porosity": float(values["porosity"]),
            "mean_diameter": float(values["mean_diameter"]),
            "final_pair_pressure": float(values["pressure"])}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("geometry", choices=sorted(SCRIPT))
    p.add_argument("--workdir", default="specimen_run")
    p.add_argument("--liggghts", default=str(REPO / "build" / "liggghts"))
    p.add_argument("--np", type=int, default=1, help="MPI processes (results depend on it)")
    p.add_argument("--var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"))
    a, packing_args = p.parse_known_args(argv)

    work = Path(a.workdir)
    work.mkdir(parents=True, exist_ok=True)
    start = time.time()
    subprocess.run([sys.executable, str(HERE / "loose_packing.py"), a.geometry,
                    *packing_args, "--out", str(work / "loose")], check=True)
    generated = time.time()
    shutil.copy(SCRIPT[a.geometry], work / SCRIPT[a.geometry].name)
    cmd = [a.liggghts, "-in", SCRIPT[a.geometry].name, "-var", "loose", "loose",
           "-var", "out", "specimen"]
    for name, value in a.var:
        cmd += ["-var", name, value]
    cmd = mpirun_prefix(a.np) + cmd
    with open(work / "screen.txt", "w") as screen:
        proc = subprocess.run(cmd, cwd=work, env=mpi_environment(), stdout=screen,
                              stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
    if proc.returncode != 0:
        sys.exit(f"prepare_specimen.py: LIGGGHTS exited {proc.returncode}; see {work}/screen.txt")
    done = time.time()
    if a.geometry == "rect2d":
        restore_disk_density(work / "specimen.data")
    result = read_summary(work / "specimen.summary")
    result.update({"geometry": a.geometry, "packing_args": packing_args,
                   "liggghts_vars": dict(a.var), "mpi_processes": a.np,
                   "wall_time_generate_s": round(generated - start, 2),
                   "wall_time_liggghts_s": round(done - generated, 2)})
    (work / "specimen.json").write_text(json.dumps(result, indent=2) + "\n")
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
