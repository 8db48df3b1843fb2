"""PNG snapshots of 2D disk specimens, coloured by a per-atom value.

    render(path, x, y, radius, values=displacement, label="displacement (mm)",
           title="t = 2.0 s", scale=1e3)
    # or from the command line, from a dump custom file with columns id x y radius [...]:
    /usr/bin/python3 render2d.py dump.particles out.png --color disp --frame -1
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402


def render(path, x, y, radius, values=None, label=None, title=None, scale=1e3,
           cmap="viridis", vmin=None, vmax=None, extend="neither", window=None, dpi=150,
           size_inches=6.0):
    """Draws disks at true size (lengths times `scale`, default in mm) and saves PNG.

    extend: "max" marks values above vmax on the colour bar (they take vmax's colour).

    window: (xmin, xmax, ymin, ymax) in the input units, for enlarged views.
    """
    fig, ax = plt.subplots(figsize=(size_inches, size_inches))
    disks = draw(ax, x, y, radius, values=values, title=title, scale=scale, cmap=cmap,
                 vmin=vmin, vmax=vmax, window=window)
    if values is not None:
        fig.colorbar(disks, ax=ax, shrink=0.8, label=label, extend=extend)
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    plt.close(fig)


def draw(ax, x, y, radius, values=None, title=None, scale=1e3, cmap="viridis", vmin=None,
         vmax=None, window=None):
    """Draws the disks into matplotlib axes `ax` (for multi-panel figures); returns the
    collection, for a colour bar. Arguments as render()."""
    x, y, radius = (np.asarray(v, float) * scale for v in (x, y, radius))
    d = 2 * radius
    disks = EllipseCollection(d, d, np.zeros_like(d), units="xy", offsets=np.c_[x, y],
                              transOffset=ax.transData, linewidths=0.0)
    if values is None:
        disks.set_facecolor("0.6")
    else:
        disks.set_array(np.asarray(values, float))
        disks.set_cmap(cmap)
        disks.set_clim(vmin, vmax)
    ax.add_collection(disks)
    if window is None:
        pad = 2 * radius.max()
        window = (x.min() - pad, x.max() + pad, y.min() - pad, y.max() + pad)
    else:
        window = tuple(w * scale for w in window)
    ax.set_xlim(window[0], window[1])
    ax.set_ylim(window[2], window[3])
    ax.set_aspect("equal")
    unit = {1e3: "mm", 1.0: "m"}.get(scale, f"x{scale:g} m")
    ax.set_xlabel(f"x ({unit})")
    ax.set_ylabel(f"y ({unit})")
    if title:
        ax.set_title(title)
    return disks


def main(argv=None):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the repository root
    from slaking_tools.readers import read_dump
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dump")
    p.add_argument("png")
    p.add_argument("--frame", type=int, default=-1)
    p.add_argument("--color", default=None, help="dump column to colour by")
    a = p.parse_args(argv)
    frame = read_dump(a.dump)[a.frame]
    render(a.png, frame["x"], frame["y"], frame["radius"],
           values=frame[a.color] if a.color else None, label=a.color,
           title=f"step {frame['timestep']}")


if __name__ == "__main__":
    main()
