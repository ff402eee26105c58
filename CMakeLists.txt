# pvcast: implicit ray casting of parallel-vectors lines. One library per layer, linked in data-flow order:
#   pvcore (lattice, fields, mask, extraction, kernel glue) <- pvcontainer (.pvb, bricks, sparse source)
#   <- pvconverter (readers, streaming converter; OpenVDB) and pvcontainer <- pvrender (CPU and Vulkan backends,
#   paging, the frame API; Vulkan, libpng) <- pvinput (opens what a front end names) <- front ends (cli, benches).
cmake_minimum_required(VERSION 3.22)
project(pvcast VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# The Python module and the ParaView plugin link the layer libraries into shared objects.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(TBB REQUIRED)
find_package(PNG REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Catch2 2 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(EXPAT REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
# OpenVDB 10 (Debian): its headers need Boost and Imath; the library is plain -lopenvdb.
find_library(OPENVDB_LIB openvdb REQUIRED)
find_library(IMATH_LIB NAMES Imath-3_1 Imath REQUIRED)
find_package(Boost REQUIRED)
find_package(Vulkan REQUIRED)
find_program(GLSLC glslc REQUIRED)

# Instrumented builds, each in its own build folder (./run test --sanitize: build-sanitize/, ./run fuzz: build-fuzz/).
# Every report is fatal, so a sanitizer finding fails the test or is a fuzzer finding.
option(PV_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PV_FUZZ "build only the libFuzzer targets in fuzz/ (needs clang)" OFF)
if(PV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PV_FUZZ needs clang (configure with CXX=clang++); libFuzzer is part of clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                      -fsanitize-ignorelist=${CMAKE_SOURCE_DIR}/cmake/sanitize_ignore.txt)
  add_link_options(-fsanitize=address,undefined)
elseif(PV_SANITIZE)
  # UBSan recovers here so that cmake/ubsan.supp can silence third-party headers at run time (GCC has no ignore
  # list); UBSAN_OPTIONS=halt_on_error=1 still makes every other report fatal.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_compile_options(-fsanitize-ignorelist=${CMAKE_SOURCE_DIR}/cmake/sanitize_ignore.txt)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings on for our own code; third-party headers come in as SYSTEM so the tree stays warning-free.
set(PV_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)

include(cmake/layers.cmake)

# ---- core: lattice, derived fields, mask, extraction, the kernel's C++ view (shaders/ is the kernel) -------------
pv_layer(pvcore DIRS src/core SOURCES src/core/*.cpp LINKS TBB::tbb nlohmann_json::nlohmann_json)
pv_expose(pvcore shaders ${CMAKE_SOURCE_DIR}/shaders)
target_compile_definitions(pvcore PUBLIC PV_VERSION="${PROJECT_VERSION}")

# ---- container: the .pvb format, brick codec, host brick cache, halo contract, sparse source ---------------------
pv_layer(pvcontainer DIRS src/container SOURCES src/container/*.cpp LINKS pvcore PkgConfig::ZSTD ZLIB::ZLIB)

# ---- converter: readers of every input format, the streaming converter, topology building (OpenVDB) -------------
pv_layer(pvconverter DIRS converter SOURCES converter/*.cpp
         LINKS pvcontainer ZLIB::ZLIB EXPAT::EXPAT ${OPENVDB_LIB} ${IMATH_LIB})
target_include_directories(pvconverter SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})

# ---- render: camera, CPU and Vulkan backends, paging, the frame API, PNG output ----------------------------------
pv_layer(pvrender DIRS src/render SOURCES src/render/*.cpp LINKS pvcontainer Vulkan::Vulkan PNG::PNG EXPAT::EXPAT)

# ---- input: what a front end names (a data set, a file, a time series, a container) opened for render/extract ---
pv_layer(pvinput DIRS src/input SOURCES src/input/*.cpp LINKS pvconverter pvrender)

# ---- viewer: the interactive front end (GLFW window, Vulkan swapchain, Dear ImGui), built where its packages are --
# Debian's libimgui-dev 1.86 ships libimgui.a with the GLFW and Vulkan backends and imgui.pc.
pkg_check_modules(GLFW3 IMPORTED_TARGET glfw3)
pkg_check_modules(IMGUI IMPORTED_TARGET imgui)
if(GLFW3_FOUND AND IMGUI_FOUND)
  set(PV_VIEWER ON)
  pv_layer(pvviewer DIRS src/viewer SOURCES src/viewer/*.cpp LINKS pvinput PkgConfig::IMGUI PkgConfig::GLFW3)
  target_include_directories(pvviewer SYSTEM PRIVATE ${IMGUI_INCLUDE_DIRS} ${IMGUI_INCLUDEDIR}/backends)
else()
  set(PV_VIEWER OFF)
  message(STATUS "pvcast view: not built (needs libglfw3-dev and libimgui-dev)")
endif()

# ---- front ends -------------------------------------------------------------------------------------------------
# The command line is a library too, so tests can check option parsing without spawning processes.
file(GLOB PV_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
list(REMOVE_ITEM PV_CLI_SOURCES ${CMAKE_SOURCE_DIR}/src/cli/main.cpp)
pv_layer(pvcli DIRS src/cli SOURCES ${PV_CLI_SOURCES} LINKS pvinput CLI11::CLI11)
if(PV_VIEWER)
  target_link_libraries(pvcli PUBLIC pvviewer)
  target_compile_definitions(pvcli PRIVATE PV_HAVE_VIEWER)
endif()
add_executable(pvcast src/cli/main.cpp)
target_compile_options(pvcast PRIVATE ${PV_WARNINGS})
target_link_libraries(pvcast PRIVATE pvcli)

# The Python module (build/python/pvcast*.so, pybind11) and the ParaView plugin (build/paraview/, when ParaView's
# CMake package is there): front ends beside the CLI, over the same layers.
# What each may see is one interface target apiece, which the layering probes check too.
add_library(pvfront_python INTERFACE)
target_link_libraries(pvfront_python INTERFACE pvinput)
add_library(pvfront_paraview INTERFACE)
target_link_libraries(pvfront_paraview INTERFACE pvcontainer)
add_subdirectory(python)
add_subdirectory(paraview)

# Every bench/*.cpp is one benchmark executable, except the benches' option parsing: a library, so tests parse
# the option structs without running a benchmark.
add_library(pvbenchoptions STATIC bench/bench_options.cpp)
target_compile_options(pvbenchoptions PRIVATE ${PV_WARNINGS})
target_include_directories(pvbenchoptions PUBLIC ${CMAKE_SOURCE_DIR}/bench)
target_link_libraries(pvbenchoptions PRIVATE CLI11::CLI11)
file(GLOB PV_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
list(REMOVE_ITEM PV_BENCH_SOURCES ${CMAKE_SOURCE_DIR}/bench/bench_options.cpp)
foreach(src ${PV_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  string(REPLACE "_" "-" exe ${name})
  add_executable(pvcast-${exe} ${src})
  target_compile_options(pvcast-${exe} PRIVATE ${PV_WARNINGS})
  target_link_libraries(pvcast-${exe} PRIVATE pvinput pvbenchoptions)
endforeach()

# ---- shaders: compiled by glslc with its depfile (editing any shared header recompiles them), then embedded in the
# render library as uint32_t arrays. kernel_check proves the dense includer compiles too.
set(PV_SPV_DIR ${CMAKE_BINARY_DIR}/shaders)
file(MAKE_DIRECTORY ${PV_SPV_DIR})
foreach(stage kernel_check render)
  set(spv ${PV_SPV_DIR}/${stage}.spv)
  add_custom_command(OUTPUT ${spv}
    COMMAND ${GLSLC} -fshader-stage=compute --target-env=vulkan1.2 -O -I ${CMAKE_SOURCE_DIR}/shaders -I /usr/include
            -MD -MF ${spv}.d -o ${spv} ${CMAKE_SOURCE_DIR}/shaders/${stage}.comp
    DEPENDS ${CMAKE_SOURCE_DIR}/shaders/${stage}.comp
    DEPFILE ${spv}.d
    COMMENT "glslc ${stage}.comp")
  list(APPEND PV_SPV_FILES ${spv})
endforeach()
add_custom_target(shaders ALL DEPENDS ${PV_SPV_FILES})
set(PV_RENDER_SPV_CPP ${PV_SPV_DIR}/render_spv.cpp)
add_custom_command(OUTPUT ${PV_RENDER_SPV_CPP}
  COMMAND ${CMAKE_COMMAND} -DSPV=${PV_SPV_DIR}/render.spv -DOUT=${PV_RENDER_SPV_CPP} -DNAME=kRenderSpirv
          -P ${CMAKE_SOURCE_DIR}/cmake/embed_spirv.cmake
  DEPENDS ${PV_SPV_DIR}/render.spv ${CMAKE_SOURCE_DIR}/cmake/embed_spirv.cmake
  COMMENT "embed render.spv")
target_sources(pvrender PRIVATE ${PV_RENDER_SPV_CPP})

# ---- tests ------------------------------------------------------------------------------------------------------
enable_testing()
include(Catch)
file(GLOB PV_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
file(GLOB PV_VULKAN_TEST_SOURCES CONFIGURE_DEPENDS tests/test_vulkan*.cpp)
list(REMOVE_ITEM PV_TEST_SOURCES ${PV_VULKAN_TEST_SOURCES} ${CMAKE_SOURCE_DIR}/tests/test_gerris.cpp
     ${CMAKE_SOURCE_DIR}/tests/test_gerris_street.cpp ${CMAKE_SOURCE_DIR}/tests/test_gerris_3d.cpp
     ${CMAKE_SOURCE_DIR}/tests/test_gerris_tgv.cpp
     ${CMAKE_SOURCE_DIR}/tests/test_viewer.cpp)
add_executable(pvcast-tests ${PV_TEST_SOURCES})
target_compile_options(pvcast-tests PRIVATE ${PV_WARNINGS})
target_compile_definitions(pvcast-tests PRIVATE PV_CLI_PATH="$<TARGET_FILE:pvcast>" PV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(pvcast-tests pvcast)
target_link_libraries(pvcast-tests PRIVATE pvcli pvbenchoptions Catch2::Catch2WithMain)
# A case that this build cannot check (the wild .vdb size word under ASan) exits 77: skipped, visibly.
catch_discover_tests(pvcast-tests PROPERTIES SKIP_RETURN_CODE 77)
# CTest splits a test name at ';', and each half then matches no Catch2 test case, which passes having run nothing.
file(GLOB PV_TEST_SOURCES ${CMAKE_SOURCE_DIR}/tests/*.cpp)
foreach(f IN LISTS PV_TEST_SOURCES)
  file(STRINGS "${f}" pv_semicolon_names REGEX "TEST_CASE\\(\"[^\"]*;")
  if(pv_semicolon_names)
    message(FATAL_ERROR "${f}: a TEST_CASE name holds ';', which CTest would split into names that run nothing")
  endif()
endforeach()

# Device tests get their own binary and the `vulkan` label; without any Vulkan device they exit 77, which
# CTest reports as skipped (visibly), never as passed.
add_executable(pvcast-vulkan-tests ${PV_VULKAN_TEST_SOURCES})
target_compile_options(pvcast-vulkan-tests PRIVATE ${PV_WARNINGS})
target_compile_definitions(pvcast-vulkan-tests PRIVATE PV_CLI_PATH="$<TARGET_FILE:pvcast>")
add_dependencies(pvcast-vulkan-tests pvcast)
target_link_libraries(pvcast-vulkan-tests PRIVATE pvcli Catch2::Catch2WithMain)
catch_discover_tests(pvcast-vulkan-tests PROPERTIES LABELS vulkan SKIP_RETURN_CODE 77)

# The Gerris reader's tests run a tiny real simulation; without gerris2D that one exits 77 (skipped, visibly).
add_executable(pvcast-gerris-tests tests/test_gerris.cpp tests/test_gerris_street.cpp tests/test_gerris_3d.cpp
               tests/test_gerris_tgv.cpp)
target_compile_options(pvcast-gerris-tests PRIVATE ${PV_WARNINGS})
# The TGV test runs the data set script, which converts through the CLI.
target_compile_definitions(pvcast-gerris-tests PRIVATE PV_CLI_PATH="$<TARGET_FILE:pvcast>" PV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(pvcast-gerris-tests pvcast)
target_link_libraries(pvcast-gerris-tests PRIVATE pvconverter pvrender Catch2::Catch2WithMain)
catch_discover_tests(pvcast-gerris-tests PROPERTIES LABELS gerris SKIP_RETURN_CODE 77)

# The cylinder data set script checks its options before it simulates anything (no Gerris needed for that).
add_test(NAME "cylinder data set script refuses bad options" COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_make_dataset.sh)
add_test(NAME "tgv data set script refuses bad options" COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_tgv_dataset.sh)

# Under PV_SANITIZE the Python and ParaView tests get the sanitizer runtimes preloaded (cmake/sanitize_tests.cmake);
# where they cannot (not GCC) they report skipped, never passed.
include(cmake/sanitize_tests.cmake)
# The Python module's tests (label python) run Debian's Python on build/python against the CLI; without the module
# they exit 77, which CTest reports as skipped.
foreach(group keywords lines images gil convert errors agree vtk series hostile solids observer)
  if(PV_SANITIZE_SKIP)
    add_test(NAME python.${group} COMMAND sh -c "echo 'SKIP: ${PV_SANITIZE_SKIP}'; exit 77")
  else()
    add_test(NAME python.${group} COMMAND ${PVCAST_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_python.py ${group})
  endif()
  set_tests_properties(python.${group} PROPERTIES LABELS python SKIP_RETURN_CODE 77
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PVCAST_CLI=$<TARGET_FILE:pvcast>;${PV_SANITIZE_PYTHON_ENV}"
    ENVIRONMENT_MODIFICATION "${PV_SANITIZE_PYTHON_ENV_MOD}")
  if(group STREQUAL "vtk" AND PV_SANITIZE_PYTHON_VTK_ENV_MOD)
    set_property(TEST python.vtk APPEND PROPERTY ENVIRONMENT_MODIFICATION "${PV_SANITIZE_PYTHON_VTK_ENV_MOD}")
  endif()
endforeach()
# The ParaView tests (label paraview): pvbatch on 1 to 4 MPI ranks; skipped without pvbatch or the plugin.
foreach(ranks 1 2 3 4)
  if(PV_SANITIZE_SKIP)
    add_test(NAME paraview.ranks${ranks} COMMAND sh -c "echo 'SKIP: ${PV_SANITIZE_SKIP}'; exit 77")
  else()
    add_test(NAME paraview.ranks${ranks} COMMAND ${PVCAST_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_paraview_run.py
             --ranks ${ranks})
  endif()
  set_tests_properties(paraview.ranks${ranks} PROPERTIES LABELS paraview SKIP_RETURN_CODE 77 PROCESSORS ${ranks}
    ENVIRONMENT "PVCAST_CLI=$<TARGET_FILE:pvcast>;PVCAST_PLUGIN=${PVCAST_PARAVIEW_PLUGIN}"
    ENVIRONMENT_MODIFICATION "${PV_SANITIZE_PARAVIEW_ENV}")
endforeach()
# PVLines' Observer, ObserverRadius and W = liutex against `pvcast extract` (label paraview); pvbatch on one rank.
if(PV_SANITIZE_SKIP)
  add_test(NAME paraview.observer COMMAND sh -c "echo 'SKIP: ${PV_SANITIZE_SKIP}'; exit 77")
else()
  add_test(NAME paraview.observer COMMAND ${PVCAST_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_paraview_observer.py)
endif()
set_tests_properties(paraview.observer PROPERTIES LABELS paraview SKIP_RETURN_CODE 77
  ENVIRONMENT "PVCAST_CLI=$<TARGET_FILE:pvcast>;PVCAST_PLUGIN=${PVCAST_PARAVIEW_PLUGIN}"
  ENVIRONMENT_MODIFICATION "${PV_SANITIZE_PARAVIEW_ENV}")
# The VTK XML files pvcast writes (.vtp lines, .vti images), read by ParaView's VTK (python3-paraview's `import
# vtk`, hence the label); skipped without it.
add_test(NAME paraview.vtk_xml COMMAND ${PVCAST_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_vtk_xml.py)
set_tests_properties(paraview.vtk_xml PROPERTIES LABELS paraview SKIP_RETURN_CODE 77
  ENVIRONMENT "PVCAST_CLI=$<TARGET_FILE:pvcast>")
# Every front end gives the CLI's lines (tests/test_consistency.py): the CLI on containers and Python (label python),
# PVLines on 1 to 3 ranks and the .pvb reader (label paraview).
if(PV_SANITIZE_SKIP)
  add_test(NAME consistency.python COMMAND sh -c "echo 'SKIP: ${PV_SANITIZE_SKIP}'; exit 77")
  add_test(NAME consistency.paraview COMMAND sh -c "echo 'SKIP: ${PV_SANITIZE_SKIP}'; exit 77")
else()
  add_test(NAME consistency.python COMMAND ${PVCAST_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_consistency.py --part python)
  add_test(NAME consistency.paraview COMMAND ${PVCAST_PYTHON} ${CMAKE_SOURCE_DIR}/tests/test_consistency.py --part paraview)
endif()
set_tests_properties(consistency.python PROPERTIES LABELS python SKIP_RETURN_CODE 77
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PVCAST_CLI=$<TARGET_FILE:pvcast>;${PV_SANITIZE_PYTHON_ENV}"
  ENVIRONMENT_MODIFICATION "${PV_SANITIZE_PYTHON_ENV_MOD}")
set_tests_properties(consistency.paraview PROPERTIES LABELS paraview SKIP_RETURN_CODE 77 PROCESSORS 2
  ENVIRONMENT "PVCAST_CLI=$<TARGET_FILE:pvcast>;PVCAST_PLUGIN=${PVCAST_PARAVIEW_PLUGIN}"
  ENVIRONMENT_MODIFICATION "${PV_SANITIZE_PARAVIEW_ENV}")
# The viewer's tests run `pvcast view` on lavapipe, each under an X server of its own (tests/own_xvfb.sh: Xvfb picks
# a free display, so tests side by side never race for one); without Xvfb or a presentable surface they exit 77
# (skipped).
if(PV_VIEWER)
  add_executable(pvcast-viewer-tests tests/test_viewer.cpp)
  target_compile_options(pvcast-viewer-tests PRIVATE ${PV_WARNINGS})
  target_compile_definitions(pvcast-viewer-tests PRIVATE PV_CLI_PATH="$<TARGET_FILE:pvcast>" PV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(pvcast-viewer-tests pvcast)
  target_link_libraries(pvcast-viewer-tests PRIVATE pvinput Catch2::Catch2WithMain)
  catch_discover_tests(pvcast-viewer-tests TEST_SPEC "~[paraview]"
                       PROPERTIES LABELS viewer SKIP_RETURN_CODE 77 ${PV_SANITIZE_VIEWER_PROPERTIES})
  # The [paraview] cases as one test with both labels: catch_discover_tests flattens a property list, so there
  # LABELS "viewer;paraview" had become LABELS viewer and lost the skip code after it.
  add_test(NAME viewer.paraview COMMAND pvcast-viewer-tests "[paraview]")
  set_tests_properties(viewer.paraview PROPERTIES LABELS "viewer;paraview" SKIP_RETURN_CODE 77
                       ${PV_SANITIZE_VIEWER_PROPERTIES}
                       ENVIRONMENT_MODIFICATION "${PV_SANITIZE_VIEWER_PARAVIEW_ENV_MOD}")
  if(TARGET pvcast_keep_loaded)
    add_dependencies(pvcast-viewer-tests pvcast_keep_loaded)
  endif()
endif()

# The layering is a build rule: a unit of a lower layer that includes a higher one's header does not compile.
pv_layering_tests()

# The libFuzzer targets: the readers, containers and the front ends' parsers (camera files, scripts, flags), so
# they come after every layer; ./run fuzz builds only them (--target fuzzers).
if(PV_FUZZ)
  add_subdirectory(fuzz)
endif()
