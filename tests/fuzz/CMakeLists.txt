# libFuzzer harnesses of the file readers (IPACK_FUZZ=ON, clang only; see
# README.md here). Only the readers and what they call are built, with
# coverage instrumentation and ASan + UBSan: no CGAL, OpenVDB or engine, so a
# fresh fuzz build takes seconds, not the half hour of the full tree.

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "IPACK_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIB3MF REQUIRED IMPORTED_TARGET lib3MF)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)  # fuzz_3mf packs its input

# UBSan findings abort (a report alone would not stop the fuzzer).
set(IPACK_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
# libstdc++ bounds checks: a string_view or vector index past its end inside
# one allocation is invisible to ASan.
add_compile_definitions(_GLIBCXX_ASSERTIONS)

# The readers and the light files they call, by pattern so that a reader
# split into more files (mesh_io_3mf.cpp, file_io.cpp, cli_parse.cpp) needs no
# edit here; a pattern that matches nothing is fine.
set(root ${CMAKE_SOURCE_DIR})
file(GLOB IPACK_FUZZ_READER_SOURCES CONFIGURE_DEPENDS
  ${root}/geometry/mesh_io*.cpp ${root}/geometry/file_io*.cpp ${root}/geometry/mesh.cpp
  ${root}/geometry/result.cpp ${root}/geometry/transform.cpp
  ${root}/engine/layout_io.cpp ${root}/engine/rotation_mode_names.cpp
  ${root}/apps/scene_file.cpp ${root}/apps/param_table.cpp ${root}/apps/cli_parse.cpp)
add_library(ipack_fuzz_readers STATIC ${IPACK_FUZZ_READER_SOURCES})
target_include_directories(ipack_fuzz_readers PUBLIC ${root} ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(ipack_fuzz_readers PUBLIC ${IPACK_FUZZ_SANITIZERS} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(ipack_fuzz_readers PUBLIC ${IPACK_FUZZ_SANITIZERS})
target_link_libraries(ipack_fuzz_readers
  PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json PkgConfig::LIB3MF)

# One binary per reader: fuzz_<name>.
function(ipack_fuzzer name source)
  add_executable(fuzz_${name} ${source})
  target_link_libraries(fuzz_${name} PRIVATE ipack_fuzz_readers)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE ${ARGN})
endfunction()

ipack_fuzzer(off fuzz_mesh.cpp IPACK_FUZZ_EXT=".off")
ipack_fuzzer(obj fuzz_mesh.cpp IPACK_FUZZ_EXT=".obj")
ipack_fuzzer(stl_ascii fuzz_mesh.cpp IPACK_FUZZ_EXT=".stl")
ipack_fuzzer(stl_binary fuzz_mesh.cpp IPACK_FUZZ_EXT=".stl" IPACK_FUZZ_STL_BINARY)
ipack_fuzzer(ply_ascii fuzz_mesh.cpp IPACK_FUZZ_EXT=".ply")
ipack_fuzzer(ply_binary fuzz_mesh.cpp IPACK_FUZZ_EXT=".ply")
ipack_fuzzer(3mf fuzz_3mf.cpp)
target_link_libraries(fuzz_3mf PRIVATE PkgConfig::LIBZIP)
ipack_fuzzer(layout fuzz_layout.cpp)
ipack_fuzzer(scene fuzz_scene.cpp)
