"""Readers for the files LIGGGHTS writes: data files, dump custom and dump local files.

    data = read_data("specimen.data")      # dict: id, type, diameter, density, x (n,3), box
    frames = read_dump("dump.particles")   # list of dicts: timestep, box, columns by name
    values = read_vars("floor.vars")       # `variable NAME equal VALUE` lines
Thermo blocks of a log: slaking_tools.logs.read_log.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np


def read_vars(path) -> dict:
    """`variable NAME equal VALUE` lines (as loose_packing.py writes) -> {NAME: float}."""
    values = {}
    for line in Path(path).read_text().splitlines():
        words = line.split()
        if len(words) == 4 and words[0] == "variable" and words[2] == "equal":
            values[words[1]] = float(words[3])
    return values


def read_data(path) -> dict:
    """Atoms of an atom_style sphere data file (read_data or write_data format).

    Columns: id type diameter density x y z [image flags]. Rows are sorted by id.
    """
    lines = Path(path).read_text().splitlines()
    box = np.zeros((3, 2))
    natoms = None
    start = None
    for k, line in enumerate(lines):
        words = line.split("#")[0].split()
        if len(words) == 2 and words[1] == "atoms":
            natoms = int(words[0])
        elif len(words) == 4 and words[2:] in (["xlo", "xhi"], ["ylo", "yhi"], ["zlo", "zhi"]):
            box["xyz".index(words[2][0])] = [float(words[0]), float(words[1])]
        elif words and words[0] == "Atoms":
            start = k + 1
            break
    if natoms is None or start is None:
        raise ValueError(f"{path}: no atom count or Atoms section")
    rows = []
    for line in lines[start:]:
        words = line.split("#")[0].split()
        if not words:
            if rows:
                break
            continue
        rows.append([float(w) for w in words[:7]])
    table = np.array(rows)
    if len(table) != natoms:
        raise ValueError(f"{path}: {natoms} atoms announced, {len(table)} read")
    table = table[np.argsort(table[:, 0])]
    return {"id": table[:, 0].astype(int), "type": table[:, 1].astype(int),
            "diameter": table[:, 2], "density": table[:, 3], "x": table[:, 4:7], "box": box}


def read_dump(path) -> list:
    """Frames of a `dump custom` (ITEM: ATOMS) or `dump local` (ITEM: ENTRIES) text file,
    each {timestep, box (3,2), name: array}.

    Rows of each frame are sorted by `id` when there is an id column.
    """
    frames = []
    with open(path) as f:
        lines = f.read().splitlines()
    i = 0
    while i < len(lines):
        if not lines[i].startswith("ITEM: TIMESTEP"):
            i += 1
            continue
        timestep = int(lines[i + 1])
        natoms = int(lines[i + 3])
        box = np.array([[float(v) for v in lines[i + 5 + a].split()[:2]] for a in range(3)])
        names = lines[i + 8].split()[2:]
        table = np.array([[float(v) for v in row.split()] for row in
                          lines[i + 9:i + 9 + natoms]]).reshape(natoms, len(names))
        if "id" in names:
            table = table[np.argsort(table[:, names.index("id")])]
        frame = {"timestep": timestep, "box": box}
        frame.update({name: table[:, k] for k, name in enumerate(names)})
        frames.append(frame)
        i += 9 + natoms
    return frames


def read_dump_tables(path) -> dict:
    """{timestep: 2D array of the columns in dump order} for a dump custom or dump local
    file; rows sorted by `id` when there is an id column; the last frame of a step wins."""
    return {frame["timestep"]: np.column_stack([v for k, v in frame.items()
                                                if k not in ("timestep", "box")])
            for frame in read_dump(path)}
