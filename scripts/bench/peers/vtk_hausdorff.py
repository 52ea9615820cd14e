#!/usr/bin/python3
# vtk_hausdorff: the VTK peer of scripts/bench/hausdorff. Reads two PLY meshes and prints the one-sided
# maximum distances from the points of each to the cells of the other, by vtkHausdorffDistancePointSetFilter
# with the point-to-cell target distance, and the wall time of the filter (file reading not included).
#   usage: vtk_hausdorff.py a.ply b.ply   ->   forward backward seconds
import sys
import time

from vtkmodules.vtkFiltersModeling import vtkHausdorffDistancePointSetFilter
from vtkmodules.vtkIOPLY import vtkPLYReader


def read(path):
    r = vtkPLYReader()
    r.SetFileName(path)
    r.Update()
    out = r.GetOutput()
    if out.GetNumberOfPoints() == 0:
        sys.exit("vtk_hausdorff: cannot read '%s'" % path)
    return out


a, b = read(sys.argv[1]), read(sys.argv[2])
f = vtkHausdorffDistancePointSetFilter()
f.SetInputData(0, a)
f.SetInputData(1, b)
f.SetTargetDistanceMethodToPointToCell()
t0 = time.perf_counter()
f.Update()
s = time.perf_counter() - t0
d = f.GetRelativeDistance()
print("%.17g %.17g %.6f" % (d[0], d[1], s))
