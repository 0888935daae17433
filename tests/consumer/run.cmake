# CTest driver (cmake -P): installs the build tree into a prefix inside it,
# checks that the installed headers include no third-party header but
# Eigen's and only headers that were installed, then configures, builds and
# runs tests/consumer against that prefix. Arguments: IPACK_BUILD_DIR,
# IPACK_SOURCE_DIR, GENERATOR, CMAKE_MAKE_PROGRAM, COMPILER_LAUNCHER, and the
# build's CXX_FLAGS and LINKER_FLAGS (a sanitizer build's static libraries
# link only into a program built with the same sanitizers).
set(work ${IPACK_BUILD_DIR}/consumer)
set(prefix ${work}/prefix)
file(REMOVE_RECURSE ${work})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}")
  endif()
  message("${what}: ok\n${out}")
endfunction()

run("cmake --install" ${CMAKE_COMMAND} --install ${IPACK_BUILD_DIR} --prefix ${prefix})
foreach(installed bin/ipack lib/cmake/ipack/ipackConfig.cmake lib/cmake/ipack/ipackTargets.cmake
                  include/ipack/engine/pack.h)
  if(NOT EXISTS ${prefix}/${installed})
    message(FATAL_ERROR "not installed: ${installed}")
  endif()
endforeach()

# Light public headers: the standard library, Eigen and ipack's own only.
file(GLOB_RECURSE headers RELATIVE ${prefix}/include/ipack ${prefix}/include/ipack/*.h)
foreach(header ${headers})
  file(STRINGS ${prefix}/include/ipack/${header} includes REGEX "^[ \t]*#[ \t]*include")
  foreach(line ${includes})
    if(line MATCHES "<(CGAL|openvdb|tbb|oneapi|nlopt|lib3mf|Lib3MF|nlohmann|boost|gmp|mpfr|CLI|png)[/.>]")
      message(FATAL_ERROR "installed header ${header} includes a third-party header: ${line}")
    endif()
    if(line MATCHES "\"([^\"]+)\"" AND NOT EXISTS ${prefix}/include/ipack/${CMAKE_MATCH_1})
      message(FATAL_ERROR "installed header ${header} includes ${CMAKE_MATCH_1}, which is not installed")
    endif()
  endforeach()
endforeach()
list(LENGTH headers header_count)
message("installed headers: ${header_count}, none includes a third-party header but Eigen's")

set(configure ${CMAKE_COMMAND} -S ${IPACK_SOURCE_DIR}/tests/consumer -B ${work}/build -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
if(CMAKE_MAKE_PROGRAM)
  list(APPEND configure -DCMAKE_MAKE_PROGRAM=${CMAKE_MAKE_PROGRAM})
endif()
if(COMPILER_LAUNCHER)
  list(APPEND configure -DCMAKE_CXX_COMPILER_LAUNCHER=${COMPILER_LAUNCHER})
endif()
if(CXX_FLAGS)
  list(APPEND configure "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}")
endif()
if(LINKER_FLAGS)
  list(APPEND configure "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}")
endif()
run("configure tests/consumer" ${configure})
run("build tests/consumer" ${CMAKE_COMMAND} --build ${work}/build -j2)
run("run ipack_consumer" ${work}/build/ipack_consumer)
