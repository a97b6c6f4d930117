"""The .vtu and .pvd files flexgrip writes, read by VTK (Debian's python3-vtk9) as ParaView reads
them (issue 16): ASCII and raw appended binary, 2-D and 3-D, and the creep time series.

The checks are physical, not textual: the moving block's nodes, read through VTK, must have
turned rigidly by the angle the CLI reports, and the series' times must be the CLI's.
"""

import json
import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import vtk
from vtk.util.numpy_support import vtk_to_numpy


def read_vtu(path):
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(path))
    reader.Update()
    assert reader.GetErrorCode() == 0, path
    grid = reader.GetOutput()
    assert grid.GetNumberOfPoints() > 0, path
    return grid


def point_array(grid, name):
    a = grid.GetPointData().GetArray(name)
    assert a is not None, name
    return vtk_to_numpy(a)


def block_rotation(grid):
    """The in-plane rotation of the "moving" node set, rad: least-squares rigid fit (2-D Procrustes)."""
    x = vtk_to_numpy(grid.GetPoints().GetData())[:, :2]
    u = point_array(grid, "displacement_m")[:, :2]
    moving = point_array(grid, "set:moving") > 0.5
    p, q = x[moving], x[moving] + u[moving]
    p, q = p - p.mean(axis=0), q - q.mean(axis=0)
    return math.atan2(np.sum(p[:, 0] * q[:, 1] - p[:, 1] * q[:, 0]), np.sum(p[:, 0] * q[:, 0] + p[:, 1] * q[:, 1]))


@pytest.mark.parametrize("model,hinge,cell_type", [("2d", 2, vtk.VTK_QUADRATIC_TRIANGLE), ("3d", 1, vtk.VTK_QUADRATIC_TETRA)])
def test_hinge_vtu_ascii_and_binary_read_by_vtk(cli, tmp_path, model, hinge, cell_type):
    grids = {}
    for encoding in ("ascii", "binary"):
        out = tmp_path / encoding
        extra = ["--vtu-binary"] if encoding == "binary" else []
        j = cli.json("--out", str(out), "hinges", "--model", model, "--hinge", str(hinge), "--intervals", "1", "--axial-loads", "", "--support-angles", "", "--vtu", *extra)
        h = j["hinges"][0]
        grid = read_vtu(out / f"hinge{hinge}_{model}_30deg.vtu")
        assert grid.GetNumberOfCells() == h["elements"]
        assert all(grid.GetCellType(i) == cell_type for i in range(grid.GetNumberOfCells()))
        # the moving block turned rigidly by +θ_max (its nodes are displaced, not just marked)
        assert block_rotation(grid) == pytest.approx(math.radians(30.0), rel=1e-9)
        vm = vtk_to_numpy(grid.GetCellData().GetArray("von_mises_Pa"))
        assert vm.max() == pytest.approx(max(p["max_von_mises"] for p in h["curve"]), rel=1e-11)
        grids[encoding] = grid
    # the binary file holds the same numbers, to the 12 digits the text keeps
    a, b = (point_array(grids[e], "displacement_m") for e in ("ascii", "binary"))
    assert np.max(np.abs(a - b)) <= 1e-11 * np.max(np.abs(b))
    assert np.array_equal(vtk_to_numpy(grids["ascii"].GetCells().GetConnectivityArray()),
                          vtk_to_numpy(grids["binary"].GetCells().GetConnectivityArray()))


@pytest.mark.parametrize("binary", [False, True])
def test_creep_series_pvd_read_by_vtk(cli, tmp_path, binary):
    out = tmp_path / "creep"
    extra = ["--vtu-binary"] if binary else []
    j = cli.json("--out", str(out), "creep", "fem", "--hinge", "1", "--moment", "5 N*mm", "--until", "1e4 s", "--vtu", *extra)
    pvd = ET.parse(out / "hinge1_2d_creep.pvd").getroot()
    assert pvd.get("type") == "Collection"
    steps = [(float(d.get("timestep")), d.get("file")) for d in pvd.iter("DataSet")]
    times = [0.0] + [p["time"] for p in j["curve"]]
    angles = [j["instantaneous_angle"]] + [p["angle"] for p in j["curve"]]
    assert np.allclose([t for t, _ in steps], times, rtol=1e-11, atol=0.0)
    rotations = [block_rotation(read_vtu(out / f)) for _, f in steps]
    # each frame's block rotation is the CLI's angle at that time: the creep, frame by frame
    assert np.allclose(rotations, angles, rtol=1e-9, atol=0.0)
    assert all(b > a for a, b in zip(rotations, rotations[1:]))  # held moment: the hinge creeps on
