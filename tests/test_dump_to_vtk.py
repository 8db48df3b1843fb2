"""postprocess/dump_to_vtk.py: a dump frame becomes a .vtp with one point per particle
and every column as point data, in a .pvd time series."""
import sys
from pathlib import Path

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "postprocess"))
import dump_to_vtk  # noqa: E402

DUMP = """ITEM: TIMESTEP
{step}
ITEM: NUMBER OF ATOMS
3
ITEM: BOX BOUNDS mm mm pp
0 1
0 1
-0.5 0.5
ITEM: ATOMS id type x y z vx vy radius
3 1 0.3 0.1 0 0.0 1.0 0.05
1 1 0.1 0.2 0 2.0 0.0 0.04
2 1 0.2 0.3 0 0.0 0.0 0.06
"""


def test_frames_become_vtp_files_with_point_data(tmp_path):
    dump = tmp_path / "dump.test"
    dump.write_text(DUMP.format(step=0) + DUMP.format(step=100))
    paths = dump_to_vtk.convert(dump, tmp_path / "vtk")
    assert [p.name for p in paths] == ["dump.test.0.vtp", "dump.test.100.vtp"]
    pvd = (tmp_path / "vtk" / "dump.test.pvd").read_text()
    assert 'timestep="100" file="dump.test.100.vtp"' in pvd

    reader = vtkXMLPolyDataReader()
    reader.SetFileName(str(paths[1]))
    reader.Update()
    poly = reader.GetOutput()
    assert poly.GetNumberOfPoints() == 3
    points = vtk_to_numpy(poly.GetPoints().GetData())
    # rows are sorted by id: atom 1 first
    np.testing.assert_allclose(points[0], [0.1, 0.2, 0.0])
    radius = vtk_to_numpy(poly.GetPointData().GetArray("radius"))
    np.testing.assert_allclose(radius, [0.04, 0.06, 0.05])
    velocity = vtk_to_numpy(poly.GetPointData().GetArray("velocity"))
    np.testing.assert_allclose(velocity[0], [2.0, 0.0, 0.0])
