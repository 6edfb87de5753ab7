"""Reads kiln's VTK output with VTK's own XML reader (the one ParaView uses) and prints, as
JSON, the collection's entries and the points, cell counts and point and cell arrays of its
last file."""
import json
import sys
import xml.etree.ElementTree as ET

from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

pvd = sys.argv[1]
entries = [
    (float(d.get("timestep")), d.get("file"))
    for d in ET.parse(pvd).getroot().iter("DataSet")
]
folder = pvd.rsplit("/", 1)[0]
reader = vtkXMLPolyDataReader()
reader.SetFileName(folder + "/" + entries[-1][1])
reader.Update()
poly = reader.GetOutput()
data = poly.GetPointData()
arrays = {
    data.GetArrayName(k): vtk_to_numpy(data.GetArray(k)).tolist()
    for k in range(data.GetNumberOfArrays())
}
cells = poly.GetCellData()
cell_arrays = {
    cells.GetArrayName(k): vtk_to_numpy(cells.GetArray(k)).tolist()
    for k in range(cells.GetNumberOfArrays())
}
print(
    json.dumps(
        {
            "entries": entries,
            "points": vtk_to_numpy(poly.GetPoints().GetData()).tolist(),
            "vertices": poly.GetNumberOfVerts(),
            "lines": poly.GetNumberOfLines(),
            "polys": poly.GetNumberOfPolys(),
            "arrays": arrays,
            "cell_arrays": cell_arrays,
        }
    )
)
