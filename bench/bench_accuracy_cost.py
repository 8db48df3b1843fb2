#!/usr/bin/env python3
"""Accuracy against cost on a small 2D slaking case (issue 7, section 1): each cost knob varied
alone against the most accurate setting affordable here, wall time and error recorded.

Case: input-scripts/slaking2d/in.slaking2d with the paper's model (contact_bond.in,
swell_fix.in), t_mu 50 N, 2 wet-dry cycles, on a --size x --size mm specimen (seed 1) instead
of the paper's 100 x 100 mm: the whole study has to fit into minutes on a shared 2-core machine.
Observables (from counts.0.txt and postprocess/slaking2d.py's results.json): final intact-bond
fraction, bonds broken while swelling and while shrinking, specimen area change at the end.

    /usr/bin/python3 bench/bench_accuracy_cost.py [--size 0.02] [--workdir /tmp/acc]
        -> bench/results/accuracy_cost.json, bench/results/accuracy_cost.png
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
BIN = REPO / "build" / "liggghts"

REFERENCE = {"speedup": 50, "dt": 2.5e-7, "damping_ratio": 0.05, "ramp": 0.0}
# each knob alone; the nominal settings of input-scripts/slaking2d are dt 5e-7, damping 0.05
KNOBS = {
    "speedup": [100, 200, 400],
    "dt": [5e-7, 1e-6],
    "damping_ratio": [0.1, 0.2],
    "ramp": [0.1],
}


def run_case(workdir, specimen, settings):
    workdir.mkdir(parents=True, exist_ok=True)
    args = [str(BIN), "-in", str(REPO / "input-scripts/slaking2d/in.slaking2d"), "-log", "log.liggghts",
            "-var", "specimen", str(specimen), "-var", "t_mu", "50",
            "-var", "contact_file", "../common/contact_bond.in",
            "-var", "swell_file", "../common/swell_fix.in", "-var", "output_every", "200",
            "-var", "thermo_every", "100000"]
    for name, value in settings.items():
        args += ["-var", name, repr(value)]
    t0 = time.time()
    out = subprocess.run(args, cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.time() - t0
    if out.returncode:
        raise SystemExit(f"{workdir}: exit {out.returncode}\n{out.stdout[-3000:]}")
    loop = sum(float(x) for x in re.findall(r"Loop time of ([0-9.eE+-]+)", out.stdout))
    # the case runs in checkpoint chunks (run_with_checkpoints.in): add them up
    steps = sum(int(n) for n, _ in re.findall(r"for (\d+) steps with (\d+) atoms", out.stdout))
    atoms = int(re.findall(r"for (\d+) steps with (\d+) atoms", out.stdout)[-1][1])
    subprocess.run([sys.executable, str(REPO / "postprocess/slaking2d.py"), ".", "--speedup",
                    str(settings["speedup"]), "--dt", str(settings["dt"])], cwd=workdir,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    counts = np.loadtxt(workdir / "counts.0.txt", comments="#", ndmin=2)
    res = json.loads((workdir / "results.json").read_text())
    formed = counts[0, 6]
    area = [s for s in res.get("snapshots", []) if "area_change" in s]
    return {
        "settings": settings, "wall_s": wall, "loop_s": loop, "steps": steps, "atoms": atoms,
        "intact_fraction": counts[-1, 6] / formed if formed else float("nan"),
        "broken_swelling_fraction": counts[-1, 9] / formed, "broken_shrinking_fraction": counts[-1, 10] / formed,
        "area_change": area[-1]["area_change"] if area else None,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=float, default=0.02, help="specimen width = height, m")
    ap.add_argument("--workdir", default="/tmp/acc")
    ap.add_argument("--replot", action="store_true", help="plot and tabulate the recorded JSON only")
    a = ap.parse_args()
    out = REPO / "bench" / "results" / "accuracy_cost.json"
    if a.replot:
        record = json.loads(out.read_text())
        report(record["runs"], record["size_m"])
        return
    work = Path(a.workdir)
    work.mkdir(parents=True, exist_ok=True)
    common = work / "common"
    if not common.exists():
        os.symlink(REPO / "input-scripts/common", common)
    spec = work / "spec" / "specimen.data"
    if not spec.exists():
        subprocess.run([sys.executable, str(REPO / "input-scripts/specimen/prepare_specimen.py"), "rect2d",
                        "--width", str(a.size), "--height", str(a.size), "--seed", "1",
                        "--workdir", str(spec.parent), "--liggghts", str(BIN)], check=True,
                       stdout=subprocess.DEVNULL)
    runs = {"reference": run_case(work / "reference", spec, dict(REFERENCE))}
    print("reference", runs["reference"], flush=True)
    for knob, values in KNOBS.items():
        for v in values:
            name = f"{knob}={v}"
            runs[name] = run_case(work / name, spec, {**REFERENCE, knob: v})
            print(name, runs[name], flush=True)
    out.write_text(json.dumps({"size_m": a.size, "reference": REFERENCE, "runs": runs}, indent=2) + "\n")
    report(runs, a.size)


# serial throughput of this scene's model (paper's law + swelling + floor + gravity, 2D) on
# this machine when a core is free: bench/results/throughput_mpi.json, slaking_1rank
SERIAL_RATE = 5.3e6  # particle-steps per second per core


def report(runs, size):
    """Errors against the reference; cost = particle-steps (the loop times of this shared
    machine scatter by 4x between runs of the same cost), converted at SERIAL_RATE."""
    ref = runs["reference"]
    obs = ["intact_fraction", "broken_swelling_fraction", "broken_shrinking_fraction", "area_change"]
    for r in runs.values():
        r["error"] = {o: (r[o] - ref[o]) if r[o] is not None and ref[o] is not None else None for o in obs}
        r["particle_steps"] = r["steps"] * r["atoms"]
        r["core_seconds_at_serial_rate"] = r["particle_steps"] / SERIAL_RATE
        r["cost_ratio"] = r["particle_steps"] / (ref["steps"] * ref["atoms"])

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, o, label in ((axes[0], "intact_fraction", "error in final intact-bond fraction"),
                         (axes[1], "area_change", "error in final area change")):
        for knob in KNOBS:
            pts = [(r["core_seconds_at_serial_rate"], abs(r["error"][o])) for n, r in runs.items()
                   if n.startswith(knob + "=") and r["error"][o] is not None]
            if pts:
                ax.plot(*zip(*pts), "o-", label=knob)
        ax.axvline(ref["core_seconds_at_serial_rate"], color="k", ls=":", label="reference cost")
        ax.set_xscale("log")
        ax.set_xlabel(f"cost: core-seconds at {SERIAL_RATE:.2g} particle-steps/s")
        ax.set_ylabel("|" + label + "|")
        ax.legend(fontsize=8)
    fig.suptitle(f"2D slaking, {size * 1e3:.0f} x {size * 1e3:.0f} mm, {ref['atoms']} disks: "
                 f"reference S={REFERENCE['speedup']}, dt={REFERENCE['dt']}")
    fig.tight_layout()
    fig.savefig(REPO / "bench" / "results" / "accuracy_cost.png", dpi=110)
    out = REPO / "bench" / "results" / "accuracy_cost.json"
    record = json.loads(out.read_text())
    record["runs"] = runs
    out.write_text(json.dumps(record, indent=2) + "\n")
    print("| run | steps | loop s (shared machine) | cost / ref | intact fraction | err | broken swelling | broken shrinking | area change |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for n, r in runs.items():
        ac = "n/a" if r["area_change"] is None else f"{r['area_change']:.4f}"
        print(f"| {n} | {r['steps']} | {r['loop_s']:.1f} | {r['cost_ratio']:.2f} | {r['intact_fraction']:.4f} | "
              f"{r['error']['intact_fraction']:+.4f} | {r['broken_swelling_fraction']:.4f} | "
              f"{r['broken_shrinking_fraction']:.4f} | {ac} |")


if __name__ == "__main__":
    main()
