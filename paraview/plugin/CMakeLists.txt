# The PVCast plugin: the PVCastFilters VTK module and the proxies ParaView shows for it.
paraview_add_plugin(PVCast
  VERSION "${PROJECT_VERSION}"
  MODULES PVCastFilters
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/../PVCastFilters/vtk.module"
  SERVER_MANAGER_XML PVCast.xml)
# The layers' symbols stay inside the plugin, so it can share a process with the Python module's copy.
target_link_options(PVCast PRIVATE -Wl,--exclude-libs,ALL)
