cmake_minimum_required(VERSION 3.20)
project(ipack VERSION 0.1.0 LANGUAGES CXX)

# Packs irregular closed meshes into a container mesh (paper: "Packing
# Irregular Objects in 3D Space via Hybrid Optimization") and certifies layouts.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
option(IPACK_BUILD_TESTS "Build the Catch2 test suite" ON)
option(IPACK_FUZZ "Build only the libFuzzer harnesses of the file readers (clang; scripts/fuzz.sh)" OFF)

# The layout format fixes R·v + t to be evaluated without fused multiply-add
# (geometry/transform.h rigid_apply): no contraction anywhere in the project,
# the fuzz build included, so that its readers compute as the shipped ones.
add_compile_options(-ffp-contract=off)

if(IPACK_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

# Order matters (see ../shared/PLATFORM.md): TBB before OpenVDB, CONFIG mode
# for everything found after CGAL so CGAL's Find modules do not win.
find_package(TBB CONFIG REQUIRED)
list(APPEND CMAKE_MODULE_PATH "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB")
find_package(OpenVDB REQUIRED)
find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
include(CGAL_TBB_support)  # CGAL::TBB_support: the parallel Delaunay_triangulation_3
find_package(NLopt CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIB3MF REQUIRED IMPORTED_TARGET lib3MF)
# LEMON's network simplex: the assignment of object swapping (engine/combinatorial/assignment.cpp).
find_package(lemon CONFIG REQUIRED)
# TetGen is not used (README "Dependencies"); OpenMesh only by the tests, below.

# FindOpenVDB flips BUILD_SHARED_LIBS on: every library below says STATIC.
# Dependencies are PRIVATE unless a public header includes them: only Eigen
# (geometry/mesh.h) and the ipack modules themselves are PUBLIC.
include(GNUInstallDirs)
set(IPACK_WARNINGS -Wall -Wextra -Wno-maybe-uninitialized -Wno-unused-parameter)

# Sources are globbed per module so that adding a file needs no CMake edit.
file(GLOB_RECURSE IPACK_GEOMETRY_SOURCES CONFIGURE_DEPENDS geometry/*.cpp)
add_library(ipack_geometry STATIC ${IPACK_GEOMETRY_SOURCES})
add_library(ipack::geometry ALIAS ipack_geometry)
# Installed headers keep their module paths under include/ipack: consumers
# write #include "engine/pack.h" (or <ipack/engine/pack.h>), as the sources do.
target_include_directories(ipack_geometry PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ipack> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ipack_geometry
  PUBLIC Eigen3::Eigen
  PRIVATE CGAL::CGAL CGAL::TBB_support TBB::tbb PkgConfig::LIB3MF)
target_compile_options(ipack_geometry PRIVATE ${IPACK_WARNINGS})

file(GLOB_RECURSE IPACK_VDB_SOURCES CONFIGURE_DEPENDS vdb/*.cpp)
add_library(ipack_vdb STATIC ${IPACK_VDB_SOURCES} )
add_library(ipack::vdb ALIAS ipack_vdb)
target_link_libraries(ipack_vdb PUBLIC ipack::geometry PRIVATE OpenVDB::openvdb)
target_compile_options(ipack_vdb PRIVATE ${IPACK_WARNINGS})

file(GLOB_RECURSE IPACK_ENGINE_SOURCES CONFIGURE_DEPENDS engine/*.cpp)
add_library(ipack_engine STATIC ${IPACK_ENGINE_SOURCES})
add_library(ipack::engine ALIAS ipack_engine)
target_link_libraries(ipack_engine
  PUBLIC ipack::geometry ipack::vdb
  PRIVATE NLopt::nlopt nlohmann_json::nlohmann_json TBB::tbb ${LEMON_LIBRARIES})
target_include_directories(ipack_engine SYSTEM PRIVATE ${LEMON_INCLUDE_DIRS})
target_compile_options(ipack_engine PRIVATE ${IPACK_WARNINGS})

file(GLOB IPACK_APP_SOURCES CONFIGURE_DEPENDS apps/*.cpp)
add_executable(ipack ${IPACK_APP_SOURCES})
target_link_libraries(ipack PRIVATE ipack::engine CLI11::CLI11 nlohmann_json::nlohmann_json PNG::PNG TBB::tbb)
target_compile_options(ipack PRIVATE ${IPACK_WARNINGS})
# `ipack view` inlines three.js into its pages, read at run time from here
# (Debian's libjs-three; the IPACK_THREE_DIR environment variable overrides it).
set(IPACK_THREE_DIR "/usr/share/javascript/three" CACHE PATH "three.js r111 with examples/js/controls (libjs-three)")
target_compile_definitions(ipack PRIVATE IPACK_THREE_DIR="${IPACK_THREE_DIR}")

# bench/holes_bench.sh's tool: the hole detectors on one layout (not built by default).
add_executable(holes_bench EXCLUDE_FROM_ALL bench/holes_bench.cpp)
target_link_libraries(holes_bench PRIVATE ipack::engine nlohmann_json::nlohmann_json)
target_compile_options(holes_bench PRIVATE ${IPACK_WARNINGS})

# cmake --install: the program, the public headers (none includes a
# third-party header but Eigen's) and the CMake package ipack
# (find_package(ipack) gives ipack::engine, ipack::geometry, ipack::vdb).
include(CMakePackageConfigHelpers)
set_target_properties(ipack_geometry PROPERTIES EXPORT_NAME geometry)
set_target_properties(ipack_vdb PROPERTIES EXPORT_NAME vdb)
set_target_properties(ipack_engine PROPERTIES EXPORT_NAME engine)
install(TARGETS ipack RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ipack_geometry ipack_vdb ipack_engine EXPORT ipackTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY geometry engine vdb DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ipack
  FILES_MATCHING PATTERN "*.h" PATTERN "openvdb_mesh.h" EXCLUDE)  # OpenVDB's types: vdb/*.cpp only
set(IPACK_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ipack)
install(EXPORT ipackTargets NAMESPACE ipack:: DESTINATION ${IPACK_CMAKE_DIR})
configure_package_config_file(cmake/ipackConfig.cmake.in ${CMAKE_BINARY_DIR}/ipackConfig.cmake
  INSTALL_DESTINATION ${IPACK_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/ipackConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/ipackConfig.cmake ${CMAKE_BINARY_DIR}/ipackConfigVersion.cmake
  DESTINATION ${IPACK_CMAKE_DIR})

# The cost of one stage step against the object count (bench/scaling_bench.sh).
add_executable(ipack_stage_bench bench/stage_bench.cpp)
target_link_libraries(ipack_stage_bench PRIVATE ipack::engine TBB::tbb)
target_compile_options(ipack_stage_bench PRIVATE ${IPACK_WARNINGS})

if(IPACK_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  # An independent reader of the files ipack writes (tests/geometry/mesh_io_interop_test.cpp).
  find_package(OpenMesh CONFIG REQUIRED)  # CONFIG, or CGAL's FindOpenMesh wins
  enable_testing()
  include(Catch)
  file(GLOB_RECURSE IPACK_TEST_SUPPORT CONFIGURE_DEPENDS tests/support/*.cpp)
  add_library(ipack_test_support STATIC ${IPACK_TEST_SUPPORT})
  target_include_directories(ipack_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  # The brute-force exact check (tests/support/exact_check.cpp) computes in GMP rationals.
  find_library(GMPXX_LIBRARY gmpxx REQUIRED)
  find_library(GMP_LIBRARY gmp REQUIRED)
  target_link_libraries(ipack_test_support PUBLIC ipack::engine PRIVATE Catch2::Catch2 ${GMPXX_LIBRARY} ${GMP_LIBRARY})
  target_compile_definitions(ipack_test_support PUBLIC
    IPACK_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" IPACK_BINARY="$<TARGET_FILE:ipack>")
  # One test binary per module, so a change in one module relinks one binary.
  # view: `ipack view` pages in headless Chromium, CTest label "browser".
  # The installed package, consumed by tests/consumer (a project of its own)
  # from a prefix inside the build tree. CTest label "install".
  add_test(NAME "install: a consumer project finds ipack, packs 10 cubes and certifies them"
    COMMAND ${CMAKE_COMMAND} -DIPACK_BUILD_DIR=${CMAKE_BINARY_DIR} -DIPACK_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
            -DCMAKE_MAKE_PROGRAM=${CMAKE_MAKE_PROGRAM} -DGENERATOR=${CMAKE_GENERATOR}
            -DCOMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
            "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/consumer/run.cmake)
  set_tests_properties("install: a consumer project finds ipack, packs 10 cubes and certifies them"
    PROPERTIES LABELS install TIMEOUT 900)
  # A failing test whose name has ": " past the console width must report
  # and end (tests/catch_width/long_name_failure.cpp): at most 100 kB of
  # output, exit code 1 (one test failed), within 60 s.
  add_executable(ipack_catch_width_check tests/catch_width/long_name_failure.cpp)
  target_link_libraries(ipack_catch_width_check PRIVATE ipack_test_support Catch2::Catch2)
  add_test(NAME "support: a failing test with a colon past the console width reports and ends"
    COMMAND bash -c "set -o pipefail; timeout 60 \"$0\" 2>&1 | head -c 100000 > \"$1\"; rc=$?; \
grep -q 'test cases: 1 | 1 failed' \"$1\" && [ $rc -eq 1 ]"
            $<TARGET_FILE:ipack_catch_width_check> ${CMAKE_CURRENT_BINARY_DIR}/catch_width_check.log)
  set_tests_properties("support: a failing test with a colon past the console width reports and ends"
    PROPERTIES LABELS support TIMEOUT 120)
  foreach(module geometry vdb engine apps view)
    file(GLOB_RECURSE tests CONFIGURE_DEPENDS tests/${module}/*_test.cpp)
    if(tests)
      add_executable(ipack_${module}_tests ${tests})
      target_link_libraries(ipack_${module}_tests PRIVATE ipack_test_support Catch2::Catch2 nlohmann_json::nlohmann_json)
      add_dependencies(ipack_${module}_tests ipack)
      if(module STREQUAL "geometry")
        target_link_libraries(ipack_geometry_tests PRIVATE OpenMeshCore)
      endif()
      if(module STREQUAL "apps")
        target_link_libraries(ipack_apps_tests PRIVATE PNG::PNG)  # reads back ipack render's pictures
      endif()
      set(labels ${module})
      if(module STREQUAL "view")
        set(labels browser)
      endif()
      catch_discover_tests(ipack_${module}_tests TEST_PREFIX "${module}: " PROPERTIES LABELS ${labels})
    endif()
  endforeach()
endif()
