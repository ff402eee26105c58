# Loads a .pvcc into a ParaView render view with ParaView's own reader and prints the camera it ends up with.
# Run with pvpython under an X server (ParaView 5.11 on Debian renders through X only):
# tests/own_xvfb.sh pvpython pvcc_paraview.py FILE
import sys

from paraview import servermanager as sm
from paraview.simple import CreateRenderView

view = CreateRenderView()
reader = sm.vtkSMCameraConfigurationReader()
reader.SetRenderViewProxy(view.SMProxy)
if not reader.ReadConfiguration(sys.argv[1]):
    sys.exit("ParaView could not read " + sys.argv[1])
for name in ("CameraPosition", "CameraFocalPoint", "CameraViewUp"):
    print(name, " ".join(repr(float(x)) for x in view.GetPropertyValue(name)))
