"""Renders a kiln VTK frame the way ParaView would show it (VTK's own reader and renderer,
offscreen): spheres of each particle's radius, coloured by a point array, walls in grey,
looking along the drum axis.

    python3 scripts/vtk_snapshot.py out/drum_small/particles_00091432.vtp species out.png

Needs `python3 -m pip install vtk`; the walls are read from the matching *_walls_*.vtp.
"""
import os
import sys

import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (registers the OpenGL back end)
from vtkmodules.vtkFiltersSources import vtkSphereSource
from vtkmodules.vtkIOImage import vtkPNGWriter
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
from vtkmodules.vtkRenderingCore import (
    vtkActor,
    vtkGlyph3DMapper,
    vtkRenderer,
    vtkRenderWindow,
    vtkWindowToImageFilter,
)

path, array, out = sys.argv[1], sys.argv[2], sys.argv[3]


def spheres(file, colour_by):
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(file)
    reader.Update()
    data = reader.GetOutput()
    data.GetPointData().SetActiveScalars("radius")
    source = vtkSphereSource()
    source.SetRadius(1.0)
    source.SetThetaResolution(24)
    source.SetPhiResolution(16)
    mapper = vtkGlyph3DMapper()
    mapper.SetInputData(data)
    mapper.SetSourceConnection(source.GetOutputPort())
    mapper.SetScaleArray("radius")
    mapper.SetScaleModeToScaleByMagnitude()
    actor = vtkActor()
    actor.SetMapper(mapper)
    if colour_by:
        values = data.GetPointData().GetArray(colour_by)
        mapper.SetScalarModeToUsePointFieldData()
        mapper.SelectColorArray(colour_by)
        mapper.SetScalarRange(values.GetRange())
        mapper.ScalarVisibilityOn()
    else:
        mapper.ScalarVisibilityOff()
        actor.GetProperty().SetColor(0.72, 0.72, 0.72)
    return actor


renderer = vtkRenderer()
renderer.SetBackground(1, 1, 1)
renderer.AddActor(spheres(path, array))
head, name = os.path.split(path)
stem, step = name.rsplit("_", 1)
walls = os.path.join(head, f"{stem}_walls_{step}")
if os.path.exists(walls):
    renderer.AddActor(spheres(walls, None))
window = vtkRenderWindow()
window.SetOffScreenRendering(1)
window.SetSize(960, 960)
window.AddRenderer(renderer)
camera = renderer.GetActiveCamera()
camera.SetPosition(0, 0, 1)
camera.SetFocalPoint(0, 0, 0)
camera.SetViewUp(0, 1, 0)
renderer.ResetCamera()
window.Render()
grab = vtkWindowToImageFilter()
grab.SetInput(window)
grab.Update()
writer = vtkPNGWriter()
writer.SetFileName(out)
writer.SetInputConnection(grab.GetOutputPort())
writer.Write()
print(f"wrote {out}")
