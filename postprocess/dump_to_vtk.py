#!/usr/bin/python3
"""Converts the frames of a LIGGGHTS `dump custom` text file into VTK PolyData files
(.vtp, one per frame, plus a .pvd time series) for ParaView.

  /usr/bin/python3 postprocess/dump_to_vtk.py dump.0.particles --out vtk/

Every dump column becomes point data (x y z are the points); vectors vx vy vz and
fx fy fz are also grouped as 'velocity' and 'force' (z = 0 when a 2D dump omits it). In ParaView, open the .pvd and
use the 'Point Gaussian' representation scaled by 'radius' to see the particles.
"""
import argparse
import sys
from pathlib import Path

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the repository root: slaking_tools
from slaking_tools.readers import read_dump  # noqa: E402

VECTORS = {"velocity": ("vx", "vy", "vz"), "force": ("fx", "fy", "fz")}


def frame_to_polydata(frame: dict) -> vtkPolyData:
    """One dump frame as vertices with every column as point data."""
    xyz = np.column_stack([frame[c] if c in frame else np.zeros_like(frame["x"])
                           for c in ("x", "y", "z")]).astype(float)
    points = vtkPoints()
    points.SetData(numpy_to_vtk(xyz, deep=True))
    vertices = vtkCellArray()
    for i in range(len(xyz)):
        vertices.InsertNextCell(1)
        vertices.InsertCellPoint(i)
    poly = vtkPolyData()
    poly.SetPoints(points)
    poly.SetVerts(vertices)
    for name, values in frame.items():
        if name in ("timestep", "box", "x", "y", "z") or np.ndim(values) != 1:
            continue
        array = numpy_to_vtk(np.asarray(values, dtype=float), deep=True)
        array.SetName(name)
        poly.GetPointData().AddArray(array)
    for name, columns in VECTORS.items():
        # 2D dumps often omit the z component: it is zero then
        if all(c in frame for c in columns[:2]):
            zero = np.zeros_like(frame[columns[0]])
            array = numpy_to_vtk(np.column_stack([frame.get(c, zero) for c in columns]), deep=True)
            array.SetName(name)
            poly.GetPointData().AddArray(array)
    return poly


def convert(dump: Path, out: Path) -> list:
    """Writes out/<dump>.<timestep>.vtp per frame and out/<dump>.pvd; returns the .vtp paths."""
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for frame in read_dump(dump):
        path = out / f"{dump.name}.{int(frame['timestep'])}.vtp"
        writer = vtkXMLPolyDataWriter()
        writer.SetFileName(str(path))
        writer.SetInputData(frame_to_polydata(frame))
        writer.Write()
        written.append((int(frame["timestep"]), path))
    entries = "\n".join(f'    <DataSet timestep="{t}" file="{p.name}"/>' for t, p in written)
    (out / f"{dump.name}.pvd").write_text(
        '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n'
        f"{entries}\n  </Collection>\n</VTKFile>\n")
    return [p for _, p in written]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dump", type=Path)
    parser.add_argument("--out", type=Path, default=Path("vtk"))
    args = parser.parse_args()
    paths = convert(args.dump, args.out)
    print(f"dump_to_vtk: wrote {len(paths)} frames to {args.out}/ ({args.dump.name}.pvd)")


if __name__ == "__main__":
    main()
