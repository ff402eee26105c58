# pvcast: implicit ray casting of parallel-vectors lines. Builds the core library, the CLI, tests and benchmarks.
cmake_minimum_required(VERSION 3.22)
project(pvcast VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(TBB REQUIRED)
find_package(PNG REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Catch2 2 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(EXPAT REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
# OpenVDB 10 (Debian): its headers need Boost and Imath; the library is plain -lopenvdb.
find_library(OPENVDB_LIB openvdb REQUIRED)
find_library(IMATH_LIB NAMES Imath-3_1 Imath REQUIRED)
find_package(Boost REQUIRED)

# Warnings on for our own code; third-party headers come in as SYSTEM so the tree stays warning-free.
set(PV_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)

file(GLOB PV_CORE_SOURCES CONFIGURE_DEPENDS src/core/*.cpp src/render/*.cpp converter/*.cpp)
add_library(pvcore STATIC ${PV_CORE_SOURCES})
target_include_directories(pvcore PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR})
target_compile_options(pvcore PRIVATE ${PV_WARNINGS})
target_compile_definitions(pvcore PUBLIC PV_VERSION="${PROJECT_VERSION}")
target_link_libraries(pvcore PUBLIC TBB::tbb PNG::PNG ZLIB::ZLIB EXPAT::EXPAT PkgConfig::ZSTD ${OPENVDB_LIB} ${IMATH_LIB})
target_include_directories(pvcore SYSTEM PUBLIC ${Boost_INCLUDE_DIRS})

# The command line is a library too, so tests can check option parsing without spawning processes.
file(GLOB PV_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
list(REMOVE_ITEM PV_CLI_SOURCES ${CMAKE_SOURCE_DIR}/src/cli/main.cpp)
add_library(pvcli STATIC ${PV_CLI_SOURCES})
target_compile_options(pvcli PRIVATE ${PV_WARNINGS})
target_link_libraries(pvcli PUBLIC pvcore CLI11::CLI11)
add_executable(pvcast src/cli/main.cpp)
target_compile_options(pvcast PRIVATE ${PV_WARNINGS})
target_link_libraries(pvcast PRIVATE pvcli)

file(GLOB PV_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
foreach(src ${PV_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  string(REPLACE "_" "-" exe ${name})
  add_executable(pvcast-${exe} ${src})
  target_compile_options(pvcast-${exe} PRIVATE ${PV_WARNINGS})
  target_link_libraries(pvcast-${exe} PRIVATE pvcore)
endforeach()

enable_testing()
include(Catch)
file(GLOB PV_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
list(REMOVE_ITEM PV_TEST_SOURCES ${CMAKE_SOURCE_DIR}/tests/test_vulkan.cpp ${CMAKE_SOURCE_DIR}/tests/test_gerris.cpp)
add_executable(pvcast-tests ${PV_TEST_SOURCES})
target_compile_options(pvcast-tests PRIVATE ${PV_WARNINGS})
target_compile_definitions(pvcast-tests PRIVATE PV_CLI_PATH="$<TARGET_FILE:pvcast>")
add_dependencies(pvcast-tests pvcast)
target_link_libraries(pvcast-tests PRIVATE pvcli Catch2::Catch2WithMain)
catch_discover_tests(pvcast-tests)

# Device tests get their own binary and the `vulkan` label; without any Vulkan device they exit 77, which
# CTest reports as skipped (visibly), never as passed.
if(EXISTS ${CMAKE_SOURCE_DIR}/tests/test_vulkan.cpp)
  add_executable(pvcast-vulkan-tests tests/test_vulkan.cpp)
  target_compile_options(pvcast-vulkan-tests PRIVATE ${PV_WARNINGS})
  target_link_libraries(pvcast-vulkan-tests PRIVATE pvcli Catch2::Catch2WithMain)
  catch_discover_tests(pvcast-vulkan-tests PROPERTIES LABELS vulkan SKIP_RETURN_CODE 77)
endif()

# The Gerris reader's tests run a tiny real simulation; without gerris2D that one exits 77 (skipped, visibly).
add_executable(pvcast-gerris-tests tests/test_gerris.cpp)
target_compile_options(pvcast-gerris-tests PRIVATE ${PV_WARNINGS})
target_link_libraries(pvcast-gerris-tests PRIVATE pvcore Catch2::Catch2WithMain)
catch_discover_tests(pvcast-gerris-tests PROPERTIES LABELS gerris SKIP_RETURN_CODE 77)

# Shaders: compiled by glslc with its depfile (editing any shared header recompiles them), then embedded in
# the library as uint32_t arrays. kernel_check proves the dense includer compiles too.
find_package(Vulkan REQUIRED)
find_program(GLSLC glslc REQUIRED)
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
target_sources(pvcore PRIVATE ${PV_RENDER_SPV_CPP})
target_link_libraries(pvcore PUBLIC Vulkan::Vulkan)
