# ctest build.no_testing: configure this source tree in a fresh directory with -DBUILD_TESTING=OFF, build it
# and install it, then check that nothing was compiled (no object file, no executable, no library) and that
# the headers and the CMake package were installed.
#   cmake -DSOURCE_DIR=<tree> -DWORK_DIR=<scratch> -DGENERATOR=<generator> [-DCXX_COMPILER=<c++>]
#         -P cmake/check_no_testing.cmake
foreach(var SOURCE_DIR WORK_DIR GENERATOR)
  if(NOT ${var})
    message(FATAL_ERROR "check_no_testing: -D${var}=... is required")
  endif()
endforeach()
set(_build ${WORK_DIR}/build)
set(_prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "check_no_testing: ${what} failed (${rc}):\n${out}\n${err}")
  endif()
endfunction()

set(_configure ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${_build} -G ${GENERATOR} -DBUILD_TESTING=OFF
               -DCMAKE_BUILD_TYPE=Release)
if(CXX_COMPILER)
  list(APPEND _configure -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
endif()
run("configure" ${_configure})

# The options defaulted from BUILD_TESTING (checked before building, so that a regression fails at once
# instead of compiling the whole suite).
file(STRINGS ${_build}/CMakeCache.txt _cache REGEX "^TSE3GNC_BUILD_(TESTS|BENCH|PYTHON):BOOL=")
foreach(line IN LISTS _cache)
  if(NOT line MATCHES "=OFF$")
    message(FATAL_ERROR "check_no_testing: expected OFF with BUILD_TESTING=OFF, got ${line}")
  endif()
endforeach()
list(LENGTH _cache _n)
if(NOT _n EQUAL 3)
  message(FATAL_ERROR "check_no_testing: TSE3GNC_BUILD_TESTS/BENCH/PYTHON not all in the cache: ${_cache}")
endif()

run("build" ${CMAKE_COMMAND} --build ${_build})
run("install" ${CMAKE_COMMAND} --install ${_build} --prefix ${_prefix})

# Nothing compiled or linked.
file(GLOB_RECURSE _built ${_build}/*.o ${_build}/*.obj ${_build}/*.a ${_build}/*.so ${_build}/*.dylib)
foreach(exe IN ITEMS test_so3 bench_lie _core)
  file(GLOB_RECURSE _e ${_build}/${exe} ${_build}/${exe}.*)
  list(APPEND _built ${_e})
endforeach()
# CMake's own compiler-identification files are not part of the build.
list(FILTER _built EXCLUDE REGEX "/CMakeFiles/[0-9.]+/Compiler(Id)?CXX/")
if(_built)
  message(FATAL_ERROR "check_no_testing: the build produced files: ${_built}")
endif()

# Installed: the headers and the exported package.
foreach(f include/tse3gnc/conventions.hpp include/tse3gnc/sim/closed_loop.hpp)
  if(NOT EXISTS ${_prefix}/${f})
    message(FATAL_ERROR "check_no_testing: ${_prefix}/${f} not installed")
  endif()
endforeach()
file(GLOB_RECURSE _config ${_prefix}/*/tse3gncConfig.cmake)
file(GLOB_RECURSE _targets ${_prefix}/*/tse3gncTargets.cmake)
if(NOT _config OR NOT _targets)
  message(FATAL_ERROR "check_no_testing: the CMake package (tse3gncConfig.cmake, tse3gncTargets.cmake) not installed")
endif()
message(STATUS "check_no_testing: nothing built; headers and package installed in ${_prefix}")
file(REMOVE_RECURSE ${WORK_DIR})
