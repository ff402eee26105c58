# What the Python, ParaView and viewer tests need to run under ./run test --sanitize (PV_SANITIZE, GCC).
# The Python module and the ParaView plugin are instrumented, but they are loaded with dlopen into programs that are
# not (/usr/bin/python3, pvbatch), and ASan must come first in a process's initial library list: those programs get
# GCC's libasan.so and libubsan.so preloaded. Only they do: the shells, mpirun, Xvfb and xauth around them are not
# pvcast's, and LeakSanitizer would report their own never-freed memory. Sets, for the test definitions:
#   PV_SANITIZE_PYTHON_ENV    ENVIRONMENT entries of a test that runs /usr/bin/python3 on pvcast's module
#   PV_SANITIZE_PYTHON_ENV_MOD  and its ENVIRONMENT_MODIFICATION entries
#   PV_SANITIZE_PYTHON_VTK_ENV_MOD  more of them for the one that imports ParaView's VTK (python.vtk)
#   PV_SANITIZE_PARAVIEW_ENV  ENVIRONMENT_MODIFICATION entries of a test that starts pvbatch from PATH
#   PV_SANITIZE_VIEWER_PROPERTIES  test properties of the viewer tests (pvcast view keeps its libraries loaded)
#   PV_SANITIZE_VIEWER_PARAVIEW_ENV_MOD  and the ENVIRONMENT_MODIFICATION of the one that also runs pvpython
#   PV_SANITIZE_SKIP          non-empty (the reason) where these tests cannot run under this compiler's sanitizers
set(PV_SANITIZE_PYTHON_ENV "")
set(PV_SANITIZE_PYTHON_ENV_MOD "")
set(PV_SANITIZE_PYTHON_VTK_ENV_MOD "")
set(PV_SANITIZE_PARAVIEW_ENV "")
set(PV_SANITIZE_VIEWER_PROPERTIES "")
set(PV_SANITIZE_VIEWER_PARAVIEW_ENV_MOD "")
set(PV_SANITIZE_SKIP "")
if(NOT PV_SANITIZE)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # clang links its runtime into executables statically: preloading its shared one into python3 would give the
  # pvcast processes the tests start two runtimes.
  set(PV_SANITIZE_SKIP "the Python and ParaView tests run under the sanitizers with GCC only (./run test --sanitize)")
  return()
endif()
execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE pv_asan
                OUTPUT_STRIP_TRAILING_WHITESPACE)
execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE pv_ubsan
                OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT IS_ABSOLUTE "${pv_asan}" OR NOT IS_ABSOLUTE "${pv_ubsan}")
  message(FATAL_ERROR "PV_SANITIZE: ${CMAKE_CXX_COMPILER} does not know where libasan.so and libubsan.so are")
endif()
set(pv_preload "${pv_asan}:${pv_ubsan}")
# PYTHONMALLOC=malloc: CPython's small-object allocator takes its arenas from mmap, which LeakSanitizer does not
# scan, so memory that only Python objects point to would read as leaked. tests/sanitize/sitecustomize.py moves the
# leak check to the interpreter's atexit, while CPython still holds what it keeps for the process's life.
set(PV_SANITIZE_PYTHON_ENV "LD_PRELOAD=${pv_preload}" "PYTHONMALLOC=malloc")
set(PV_SANITIZE_PYTHON_ENV_MOD "PYTHONPATH=path_list_append:${CMAKE_SOURCE_DIR}/tests/sanitize")
# python.vtk imports ParaView's VTK, whose wrapping loses what cmake/lsan.supp's real_initvtk names (5 objects, 320
# bytes); /usr/bin/python3 has no frame pointers, so only a full unwind reaches that frame (issue 27's run: the fast
# one stopped at _PyObject_GC_New and failed the test). Only that group pays for it (16 s become about 60 s).
set(PV_SANITIZE_PYTHON_VTK_ENV_MOD "LSAN_OPTIONS=string_append::fast_unwind_on_malloc=0")

# The viewer (and pvbatch below): pvcast is instrumented itself, but the Vulkan loader and GLFW dlclose the driver,
# layer and X libraries before exit (OpenMPI its components), so a leak of theirs reads "<unknown module>" and no
# suppression can name it. tests/sanitize/keep_loaded.cpp (preloaded after the runtimes) keeps them mapped;
# tests/own_xvfb.sh hands the preload to its command alone, and the pvpython wrapper drops it (ParaView reading a
# camera file runs no pvcast code).
set(pv_bin ${CMAKE_BINARY_DIR}/sanitize-bin)
add_library(pvcast_keep_loaded SHARED ${CMAKE_SOURCE_DIR}/tests/sanitize/keep_loaded.cpp)
set_target_properties(pvcast_keep_loaded PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${pv_bin})
set(pv_keep_preload "${pv_preload}:${pv_bin}/libpvcast_keep_loaded.so")
set(PV_SANITIZE_VIEWER_PROPERTIES ENVIRONMENT "LD_PRELOAD=${pv_keep_preload}")
find_program(PV_PVPYTHON pvpython)
if(PV_PVPYTHON)
  file(WRITE ${pv_bin}/pvpython "#!/bin/sh
# pvpython without the viewer tests' preload, for ./run test --sanitize (written by cmake/sanitize_tests.cmake)
unset LD_PRELOAD
exec \"${PV_PVPYTHON}\" \"\$@\"
")
  file(CHMOD ${pv_bin}/pvpython PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ
       GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
endif()
set(PV_SANITIZE_VIEWER_PARAVIEW_ENV_MOD "PATH=path_list_prepend:${pv_bin}")

# pvbatch (also each rank under mpirun) through a wrapper first on the ParaView tests' PATH, so that mpirun itself
# starts plain. A serial pvbatch is an MPI singleton, which would fork OpenMPI's orted with the preload in its
# environment: ess_singleton_isolated keeps it to one process. OpenMPI and ParaView have no frame pointers, so the
# frames that cmake/lsan.supp names (ompi_mpi_init, real_initvtk*) are reached only by a full unwind
# (fast_unwind_on_malloc=0: pvbatch on one rank 216-350 s instead of about 130 s on the loaded 2-core machine).
find_program(PV_PVBATCH pvbatch)
if(PV_PVBATCH)
  file(WRITE ${pv_bin}/pvbatch "#!/bin/sh
# pvbatch with the sanitizer runtimes preloaded, for ./run test --sanitize (written by cmake/sanitize_tests.cmake)
PYTHONPATH=\"${CMAKE_SOURCE_DIR}/tests/sanitize\${PYTHONPATH:+:\$PYTHONPATH}\" PYTHONMALLOC=malloc \\
  OMPI_MCA_ess_singleton_isolated=1 LSAN_OPTIONS=\"\${LSAN_OPTIONS:+\$LSAN_OPTIONS:}fast_unwind_on_malloc=0\" \\
  LD_PRELOAD=\"${pv_keep_preload}\" exec \"${PV_PVBATCH}\" \"\$@\"
")
  file(CHMOD ${pv_bin}/pvbatch PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
       WORLD_READ WORLD_EXECUTE)
  set(PV_SANITIZE_PARAVIEW_ENV "PATH=path_list_prepend:${pv_bin}")
endif()
