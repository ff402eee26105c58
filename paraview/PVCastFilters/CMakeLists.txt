# VTK classes over pvcast's core and container layers (extraction, derived fields, the .pvb format), and the W
# property's domain, a server-manager class.
set(BUILD_SHARED_LIBS OFF)  # linked into the plugin's shared object, not a library of its own
vtk_module_add_module(PVCastFilters
  CLASSES vtkPVLinesFilter vtkPVBReader vtkSMPVCastWDomain
  PRIVATE_CLASSES vtkPVCastLines vtkPVCastJoin)
vtk_module_link(PVCastFilters PRIVATE pvfront_paraview)
