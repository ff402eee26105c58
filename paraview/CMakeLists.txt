# The ParaView plugin (PVLines filter, .pvb reader) into build/paraview/PVCast/, when ParaView's CMake package is
# installed (Debian's paraview-dev). Only the RemotingCore component is asked for: without components, ParaView's
# config looks for the development files of every library VTK was built with (HDF5, LZ4, ...), which paraview-dev
# does not pull in, and asking for RemotingServerManager too wants double-conversion's. Its imported target exists
# all the same, and PVCastFilters links it (PVLines' W domain, the class colour map). Without ParaView the plugin
# is left out and the `paraview` tests report skipped.
enable_language(C)  # VTK's package search compiles C probes
include(GNUInstallDirs)
find_package(ParaView 5.11 QUIET COMPONENTS RemotingCore)
if(NOT ParaView_FOUND)
  message(STATUS "pvcast: ParaView not found, the ParaView plugin is not built")
  return()
endif()
# The plugin is a shared object ParaView loads; its VTK module is static inside it (PVCastFilters/CMakeLists.txt).
set(BUILD_SHARED_LIBS ON)
paraview_plugin_scan(PLUGIN_FILES ${CMAKE_CURRENT_SOURCE_DIR}/plugin/paraview.plugin PROVIDES_PLUGINS pv_plugins
                     ENABLE_BY_DEFAULT ON)
paraview_plugin_build(PLUGINS ${pv_plugins} RUNTIME_DESTINATION paraview LIBRARY_DESTINATION paraview
                      LIBRARY_SUBDIRECTORY "" DISABLE_XML_DOCUMENTATION ON)
set(PVCAST_PARAVIEW_PLUGIN ${CMAKE_BINARY_DIR}/paraview/PVCast/PVCast.so PARENT_SCOPE)
