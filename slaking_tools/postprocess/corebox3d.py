#!/usr/bin/python3
"""Pictures and figures of a 3D core-box run (input-scripts/corebox3d, paper Sec. 5, Fig. 9).

    /usr/bin/python3 corebox3d.py RUN_DIR --core-radius 0.01 --core-length 0.1 \\
        [--run-tag 0] [--axial-bins 10] [--sectors 12] [--results results.json]

Reads from RUN_DIR dump.<tag>.particles and bonds.<tag>.txt (ids and bond_state of every
force-carrying pair); the first frame of each is the initial state, the last the final
one. A run chained through restarts gives its tags in order (--run-tag 0,1): the first
tag's first frame is the initial state, the last tag's last frame the final one. The
counts.<tag>.txt of every tag found give the end walls' axial forces. Writes there:
- corebox_states.png: initial and final state side by side (side and top views,
  coloured by displacement), like Fig. 9, plus the unrolled lateral surface with its
  broken bonds;
- corebox_profile.png: lateral displacement against axial position;
- corebox_end_forces.png: the axial forces on the two end walls against D/D_ini (the
  swelling's restraint; the drop is the core's failure), when counts files are there;
- results.json (or --results): the profile, the end-to-middle ratios, and the broken
  bonds on the lateral surface with the linear-crack measure.
Particles of the first frame missing from the last stop it, unless --allow-missing: then
they are counted (missing_spheres and their ids) and the others measured.

The core's axis is z, centred at 0 (x = y = 0), as ../input-scripts/corebox3d makes it.
Broken bonds are the bonds intact in the first bond dump that are not intact in the last
one: a pair whose bond broke and then separated is no longer listed at all, so it is
counted by its absence. A broken bond lies on the lateral surface if the midpoint of its
two spheres, in the initial state, is within one mean diameter of the core's surface.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from slaking_tools.postprocess import gallery
from slaking_tools.postprocess.results import write_results
from slaking_tools.readers import read_dump

INTACT = 1


def read_bond_frames(path) -> list:
    """Frames of the scene's `dump local` of (id1, id2, bond_state) per pair:
    [{timestep, id1, id2, bond_state}], in file order."""
    frames = []
    for frame in read_dump(path):
        columns = [k for k in frame if k not in ("timestep", "box")]
        if len(columns) != 3:
            raise ValueError(f"{path}: expected three columns (id1 id2 bond_state), got {columns}")
        id1, id2, state = (frame[k] for k in columns)
        frames.append({"timestep": frame["timestep"], "id1": id1.astype(int),
                       "id2": id2.astype(int), "bond_state": state.round().astype(int)})
    return frames


def pair_keys(bonds, mask) -> set:
    a, b = bonds["id1"][mask], bonds["id2"][mask]
    return set(zip(np.minimum(a, b).tolist(), np.maximum(a, b).tolist()))


def broken_bonds(first, last) -> np.ndarray:
    """(n, 2) id pairs intact in `first` and not intact in `last` (or no longer listed)."""
    before = pair_keys(first, first["bond_state"] == INTACT)
    still = pair_keys(last, last["bond_state"] == INTACT)
    return np.array(sorted(before - still), dtype=int).reshape(-1, 2)


def positions(frame) -> dict:
    return {"id": frame["id"].astype(int),
            "x": np.column_stack([frame["x"], frame["y"], frame["z"]]),
            "radius": frame["radius"]}


def ejected(final, core_radius, core_length) -> np.ndarray:
    """Spheres thrown out of the core box: centre beyond 1.5 R sideways (the side walls
    stand at 1.2 R), above 2.5 R (the walls reach R), or beyond an end wall by more than R.
    They are counted, and left out of the profile and the pictures (one sphere half a metre
    away would move a bin's mean by a millimetre and the pictures' frame by metres)."""
    x, y, z = final["x"].T
    return (np.abs(x) > 1.5 * core_radius) | (y > 2.5 * core_radius) | \
        (np.abs(z) > 0.5 * core_length + core_radius)


def axial_profile(initial, final, core_length, n_bins, surface, keep=None):
    """Mean lateral (x, y) displacement per bin of initial z, for all and surface spheres
    (those in `keep`, default all)."""
    keep = np.ones(len(initial["id"]), bool) if keep is None else keep
    lateral = np.hypot(*(final["x"][:, :2] - initial["x"][:, :2]).T)
    edges = np.linspace(-core_length / 2, core_length / 2, n_bins + 1)
    k = np.clip(np.digitize(initial["x"][:, 2], edges) - 1, 0, n_bins - 1)
    mean_all = np.array([lateral[(k == i) & keep].mean() if np.any((k == i) & keep)
                         else np.nan for i in range(n_bins)])
    mean_surface = np.array([lateral[(k == i) & surface & keep].mean()
                             if np.any((k == i) & surface & keep) else np.nan
                             for i in range(n_bins)])
    return edges, mean_all, mean_surface, lateral


def end_measures(profile) -> dict:
    """How much more the ends move than the middle half of the core."""
    n = len(profile)
    middle = float(np.nanmedian(profile[n // 4: n - n // 4]))
    lo, hi = float(profile[0]), float(profile[-1])
    return {"end_lo_over_middle": lo / middle if middle > 0 else None,
            "end_hi_over_middle": hi / middle if middle > 0 else None,
            "end_hi_over_end_lo": hi / lo if lo > 0 else None}


def surface_cracks(midpoints, core_length, n_bins, n_sectors) -> dict:
    """Broken surface bonds per (azimuthal sector, axial bin) and the linear-crack measure.

    A linear crack along the axis shows as two adjacent sectors (a strip of 2/n_sectors
    of the circumference) that hold at least twice their uniform share of the broken
    surface bonds and have broken bonds in at least 70 % of the axial bins.
    """
    theta = np.mod(np.arctan2(midpoints[:, 1], midpoints[:, 0]), 2 * np.pi)
    sector = np.minimum((theta / (2 * np.pi) * n_sectors).astype(int), n_sectors - 1)
    z_edges = np.linspace(-core_length / 2, core_length / 2, n_bins + 1)
    zbin = np.clip(np.digitize(midpoints[:, 2], z_edges) - 1, 0, n_bins - 1)
    grid = np.zeros((n_sectors, n_bins), dtype=int)
    np.add.at(grid, (sector, zbin), 1)
    total = int(grid.sum())
    strips = grid + np.roll(grid, -1, axis=0)        # sectors s and s+1
    best = int(np.argmax(strips.sum(axis=1))) if total else 0
    share = float(strips[best].sum() / total) if total else 0.0
    coverage = float(np.mean(strips[best] > 0)) if total else 0.0
    return {"broken_surface_bonds": total,
            "per_sector": grid.sum(axis=1).tolist(),
            "per_axial_bin": grid.sum(axis=0).tolist(),
            "strip_start_deg": 360.0 * best / n_sectors,
            "strip_share": share,
            "strip_uniform_share": 2.0 / n_sectors,
            "strip_axial_coverage": coverage,
            "linear_crack_along_axis": bool(total and share >= 2 * 2.0 / n_sectors
                                            and coverage >= 0.7)}


def _scatter(ax, pts, radius, colour, plane, depth, vmax, cmap="viridis"):
    """Spheres projected on `plane` (two axes), drawn far to near along `depth`."""
    order = np.argsort(pts[:, depth])
    ax.set_aspect("equal")
    fig = ax.figure
    fig.canvas.draw()
    # marker size from the data scale: points per metre along the horizontal axis
    x0, x1 = ax.get_xlim()
    width_pt = ax.get_window_extent().width * 72 / fig.dpi
    per_m = width_pt / (x1 - x0)
    return ax.scatter(pts[order, plane[0]], pts[order, plane[1]],
                      s=(2 * radius[order] * per_m) ** 2, c=colour[order], cmap=cmap,
                      vmin=0, vmax=vmax, edgecolors="k", linewidths=0.1)


def plot_states(initial, final, displacement, core_radius, core_length, broken_mid,
                crack, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(3, 2, figsize=(12, 7.5),
                             gridspec_kw={"height_ratios": [1, 1, 1.1]})
    fig.subplots_adjust(hspace=0.55)
    vmax = float(np.percentile(displacement, 99)) or 1e-12
    margin = 0.6 * core_radius
    views = [("side view (x toward viewer)", (2, 1), 0), ("top view (y toward viewer)", (2, 0), 1)]
    for row, (title, plane, depth) in enumerate(views):
        for col, (state, label) in enumerate([(initial, "initial"), (final, "final")]):
            ax = axes[row, col]
            ax.set_xlim(min(-core_length / 2, final["x"][:, 2].min()) - margin,
                        max(core_length / 2, final["x"][:, 2].max()) + margin)
            ax.set_ylim(min(-1.6 * core_radius, final["x"][:, plane[1]].min() - margin),
                        max(1.6 * core_radius, final["x"][:, plane[1]].max() + margin))
            colour = np.zeros_like(displacement) if label == "initial" else displacement
            sc = _scatter(ax, state["x"], state["radius"], colour, plane, depth, vmax)
            for z in (-core_length / 2, core_length / 2):
                ax.axvline(z, color="r", lw=1)
            ax.set_title(f"{label} state, {title}", fontsize=9)
            ax.set_xlabel("z (m)")
            ax.set_ylabel("y (m)" if plane[1] == 1 else "x (m)")
    fig.colorbar(sc, ax=axes[:2, :], shrink=0.8, label="displacement (m)")
    ax = axes[2, 0]
    theta = np.degrees(np.mod(np.arctan2(broken_mid[:, 1], broken_mid[:, 0]), 2 * np.pi))
    ax.scatter(broken_mid[:, 2], theta, s=6, c="r")
    if crack["broken_surface_bonds"]:
        ax.axhspan(crack["strip_start_deg"],
                   crack["strip_start_deg"] + 720.0 / len(crack["per_sector"]),
                   color="orange", alpha=0.2, label="strip with most broken bonds")
        ax.legend(fontsize=7, loc="upper right")
    ax.set_xlim(-core_length / 2, core_length / 2)
    ax.set_ylim(0, 360)
    ax.set_xlabel("z (m)")
    ax.set_ylabel("azimuth (deg, 0 = +x, 90 = top)")
    ax.set_title(f"broken bonds on the lateral surface ({crack['broken_surface_bonds']}), "
                 f"unrolled; linear crack: {crack['linear_crack_along_axis']}", fontsize=9)
    axes[2, 1].axis("off")
    fig.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(fig)


def plot_profile(edges, mean_all, mean_surface, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    centres = 0.5 * (edges[1:] + edges[:-1])
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(1000 * centres, 1000 * mean_all, "o-", label="all spheres")
    ax.plot(1000 * centres, 1000 * mean_surface, "s--", label="lateral surface")
    ax.set_xlabel("initial axial position z (mm)")
    ax.set_ylabel("mean lateral displacement (mm)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.savefig(path, dpi=150, bbox_inches="tight")
    plt.close(fig)


def read_end_forces(run_dir) -> dict | None:
    """The end walls' axial forces of every counts.<tag>.txt in run_dir, merged by step
    (a resumed run repeats rows from its checkpoint's step: the later tag's row is kept):
    {step, d_ratio, f_end_lo, f_end_hi} arrays, or None without counts files."""
    def tag_order(f):  # counts.<tag>.txt: numbered jobs in order, other tags after them
        tag = f.name.split(".")[1]
        return (0, int(tag), "") if tag.isdigit() else (1, 0, tag)
    need = ("TimeStep", "v_d_ratio", "v_f_end_lo", "v_f_end_hi")
    rows = {}
    for f in sorted(Path(run_dir).glob("counts.*.txt"), key=tag_order):
        header = [line for line in f.read_text().splitlines() if line.startswith("# TimeStep")]
        names = header[0][2:].split() if header else []
        if not all(n in names for n in need):
            continue
        data = np.loadtxt(f, comments="#", ndmin=2)
        for row in data:
            rows[int(row[names.index("TimeStep")])] = [row[names.index(n)] for n in need[1:]]
    if not rows:
        return None
    steps = np.array(sorted(rows))
    values = np.array([rows[k] for k in steps])
    return {"step": steps, "d_ratio": values[:, 0], "f_end_lo": values[:, 1],
            "f_end_hi": values[:, 2]}


def end_force_peak(forces) -> dict:
    """The largest end force (either wall) and the state at it."""
    both = np.maximum(forces["f_end_lo"], forces["f_end_hi"])
    k = int(np.argmax(both))
    return {"step": int(forces["step"][k]), "d_ratio": float(forces["d_ratio"][k]),
            "f_end_lo_N": float(forces["f_end_lo"][k]), "f_end_hi_N": float(forces["f_end_hi"][k])}


def plot_end_forces(forces, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(9, 3.4))
    for key, label in (("f_end_lo", "end wall at -z"), ("f_end_hi", "end wall at +z")):
        ax.plot(forces["step"], forces[key] / 1e3, label=label, lw=1)
        bx.plot(forces["d_ratio"], forces[key] / 1e3, lw=1)
    ax.set_xlabel("step")
    ax.set_ylabel("axial force on the wall (kN)")
    ax.legend(fontsize=8)
    bx.set_xlabel("D/D_ini (swelling, then shrinking)")
    peak = end_force_peak(forces)
    bx.axvline(peak["d_ratio"], color="0.6", lw=0.8, ls="--")
    bx.set_title(f"peak {max(peak['f_end_lo_N'], peak['f_end_hi_N']) / 1e3:.1f} kN at "
                 f"D/D_ini {peak['d_ratio']:.4f}", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(fig)


def analyse(run_dir, core_radius, core_length, tag=0, n_bins=10, n_sectors=12,
            results_name="results.json", pictures=True, allow_missing=False) -> dict:
    run_dir = Path(run_dir)
    tags = str(tag).split(",")
    frames = read_dump(run_dir / f"dump.{tags[0]}.particles")
    if len(tags) > 1:  # a chain: from the first job's start to the last job's end
        frames = [frames[0], read_dump(run_dir / f"dump.{tags[-1]}.particles")[-1]]
    if len(frames) < 2:
        raise ValueError(f"{run_dir}: the particle dump has {len(frames)} frame(s), needs 2")
    initial, final = positions(frames[0]), positions(frames[-1])
    missing = np.setdiff1d(initial["id"], final["id"])
    if not np.array_equal(initial["id"], final["id"]):
        if not allow_missing or np.setdiff1d(final["id"], initial["id"]).size:
            raise ValueError(f"{run_dir}: particles were lost between the first and last frame "
                             f"({len(missing)} of the first are missing from the last; "
                             "--allow-missing measures the others and counts them)")
        print(f"corebox3d: {len(missing)} particles of the first frame are missing from the "
              "last (deleted or lost); measured without them", file=sys.stderr)
        keep = np.isin(initial["id"], final["id"])  # both sorted by id (read_dump)
        initial = {k: v[keep] for k, v in initial.items()}
    d_mean = 2 * float(initial["radius"].mean())
    surface = np.hypot(*initial["x"][:, :2].T) + initial["radius"] > core_radius - 0.5 * d_mean
    out = ejected(final, core_radius, core_length)
    edges, mean_all, mean_surface, lateral = axial_profile(initial, final, core_length,
                                                           n_bins, surface, ~out)
    bond_frames = read_bond_frames(run_dir / f"bonds.{tags[0]}.txt")
    if len(tags) > 1:
        bond_frames = [bond_frames[0], read_bond_frames(run_dir / f"bonds.{tags[-1]}.txt")[-1]]
    if len(bond_frames) < 2:
        raise ValueError(f"{run_dir}: bonds.{tag}.txt has {len(bond_frames)} frame(s), needs 2")
    first, last = bond_frames[0], bond_frames[-1]
    if (first["timestep"], last["timestep"]) != (frames[0]["timestep"], frames[-1]["timestep"]):
        raise ValueError(f"{run_dir}: bond frames {first['timestep']}..{last['timestep']} do not "
                         f"match particle frames {frames[0]['timestep']}..{frames[-1]['timestep']}")
    broken = broken_bonds(first, last)
    index = {i: k for k, i in enumerate(initial["id"])}
    # a bond of a missing sphere is gone with it: counted apart, not as broken
    gone = [p for p in broken if p[0] not in index or p[1] not in index]
    broken = [p for p in broken if p[0] in index and p[1] in index]
    rows = np.array([[index[a], index[b]] for a, b in broken], dtype=int).reshape(-1, 2)
    mid = 0.5 * (initial["x"][rows[:, 0]] + initial["x"][rows[:, 1]])
    on_surface = np.hypot(mid[:, 0], mid[:, 1]) > core_radius - d_mean
    crack = surface_cracks(mid[on_surface], core_length, n_bins, n_sectors)
    displacement = np.linalg.norm(final["x"] - initial["x"], axis=1)
    k_max = int(np.nanargmax(mean_all))
    results = {
        "particles": int(len(initial["id"])),
        "bonds_at_start": int(np.sum(first["bond_state"] == INTACT)),
        "bonds_broken": int(len(broken)),
        "timesteps": [int(frames[0]["timestep"]), int(frames[-1]["timestep"])],
        "axial_bin_centres_m": (0.5 * (edges[1:] + edges[:-1])).tolist(),
        "lateral_displacement_mean_m": mean_all.tolist(),
        "lateral_displacement_surface_mean_m": mean_surface.tolist(),
        "lateral_displacement_max_bin_z_m": float(0.5 * (edges[k_max] + edges[k_max + 1])),
        "lateral_displacement_max_m": float(lateral[~out].max()),
        "ejected_spheres": int(out.sum()),
        "missing_spheres": int(len(missing)),
        "missing_sphere_ids": missing.astype(int).tolist(),
        "bonds_gone_with_missing_spheres": len(gone),
        "ends": end_measures(mean_all),
        "surface": crack,
    }
    forces = read_end_forces(run_dir)
    if forces is not None:
        results["end_force_peak"] = end_force_peak(forces)
    write_results(run_dir / results_name, results)
    if pictures:
        kept = {k: v[~out] for k, v in initial.items()}, {k: v[~out] for k, v in final.items()}
        plot_states(kept[0], kept[1], displacement[~out], core_radius, core_length,
                    mid[on_surface], crack, run_dir / "corebox_states.png")
        plot_profile(edges, mean_all, mean_surface, run_dir / "corebox_profile.png")
        names = ["corebox_states.png", "corebox_profile.png"]
        if forces is not None:
            plot_end_forces(forces, run_dir / "corebox_end_forces.png")
            names.append("corebox_end_forces.png")
        for name in names:
            gallery.shrink(run_dir / name)
    return results


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog="Input of RUN_DIR: dump.<tag>.particles (dump custom with "
                                "columns id x y z radius, more allowed) and bonds.<tag>.txt "
                                "(dump local with columns id1 id2 bond_state: c_vtk_pairs[7] "
                                "c_vtk_pairs[8] c_vtk_pairs[13] of a compute pair/gran/local "
                                "pos id force history); in.corebox3d writes both.")
    p.add_argument("run_dir")
    p.add_argument("--core-radius", type=float, required=True)
    p.add_argument("--core-length", type=float, required=True)
    p.add_argument("--run-tag", default="0",
                   help="the run's tag, or a chain's tags in order (0,1)")
    p.add_argument("--axial-bins", type=int, default=10)
    p.add_argument("--sectors", type=int, default=12)
    p.add_argument("--results", default="results.json")
    p.add_argument("--allow-missing", action="store_true",
                   help="measure a run whose last frame lacks particles of the first (deleted: "
                   "delete_atoms) on the others, and count them, instead of stopping")
    a = p.parse_args(argv)
    r = analyse(a.run_dir, a.core_radius, a.core_length, a.run_tag, a.axial_bins, a.sectors,
                a.results, allow_missing=a.allow_missing)
    print(f"{r['particles']} spheres, {r['bonds_at_start']} bonds, {r['bonds_broken']} broken; "
          f"{r['surface']['broken_surface_bonds']} on the lateral surface; linear crack: "
          f"{r['surface']['linear_crack_along_axis']}; ends/middle: {r['ends']}; "
          f"{r['ejected_spheres']} thrown out of the box (left out of profile and pictures)" +
          (f"; {r['missing_spheres']} missing at the end" if r["missing_spheres"] else "") +
          (f"; end force peak {r['end_force_peak']}" if "end_force_peak" in r else ""))


if __name__ == "__main__":
    main()
