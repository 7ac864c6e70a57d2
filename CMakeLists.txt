cmake_minimum_required(VERSION 3.20)
project(tse3gnc VERSION 0.1.0 DESCRIPTION "GNC of a rigid spacecraft on SE(3)/TSE(3) near small bodies" LANGUAGES CXX)

# ---------------------------------------------------------------------------------------------------------
# The header-only library: tse3gnc::tse3gnc (headers + Eigen 3.4).
find_package(Eigen3 3.4 CONFIG REQUIRED)

add_library(tse3gnc INTERFACE)
add_library(tse3gnc::tse3gnc ALIAS tse3gnc)
target_include_directories(tse3gnc INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include>
                                             $<INSTALL_INTERFACE:include>)
target_link_libraries(tse3gnc INTERFACE Eigen3::Eigen)
target_compile_features(tse3gnc INTERFACE cxx_std_17)

if(NOT DEFINED PROJECT_IS_TOP_LEVEL)
  string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" PROJECT_IS_TOP_LEVEL)
endif()

# The CMake convention BUILD_TESTING=OFF (as set by packagers) turns tests and benchmarks off by default, so
# that configuring and installing this header-only library compiles nothing; TSE3GNC_BUILD_* still override.
set(_tse3gnc_build_default ${PROJECT_IS_TOP_LEVEL})
if(DEFINED BUILD_TESTING AND NOT BUILD_TESTING)
  set(_tse3gnc_build_default OFF)
endif()
option(TSE3GNC_BUILD_TESTS "Build the gtest suite and the embedding test" ${_tse3gnc_build_default})
option(TSE3GNC_BUILD_BENCH "Build the benchmarks" ${_tse3gnc_build_default})
option(TSE3GNC_BUILD_PYTHON "Build the pybind11 module tse3gnc._core" OFF)
option(TSE3GNC_INSTALL "Install the headers and the CMake package" ${PROJECT_IS_TOP_LEVEL})
option(TSE3GNC_NATIVE "Compile the Python module for this machine's CPU (-march=native)" OFF)
option(TSE3GNC_SANITIZE "Build tests with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
set(TSE3GNC_TEST_FILTER "" CACHE STRING "Regex: build only the tests/cpp/test_*.cpp files whose name matches")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Warning flags for our own targets only (never pushed onto users of the INTERFACE target).
add_library(tse3gnc_warnings INTERFACE)
target_compile_options(tse3gnc_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror)
# GCC 12's array-bounds / stringop checks report false positives inside Eigen's SSE packet loads of
# fixed-size float vectors (test_float: a Vec3<float> comma-initialised into a Vec6, Release, no -march): they
# stay warnings, not errors, so a GCC build of the suite never fails on them (clang keeps them all as errors).
target_compile_options(tse3gnc_warnings INTERFACE
    "$<$<CXX_COMPILER_ID:GNU>:-Wno-error=array-bounds;-Wno-error=stringop-overflow;-Wno-error=stringop-overread>")
if(TSE3GNC_SANITIZE)
  # GCC 12 reports false maybe-uninitialized warnings under the sanitizers with Eigen's debug aliasing check
  # (check_for_aliasing(dst, src) sees the not-yet-constructed dst of `const Mat3 Rt = R.transpose()`).
  # object-size is left out: ASan checks every load and store against its shadow memory, which covers what
  # object-size checks (accesses through pointers to objects of a size known at compile time), and that
  # check cost 10 % of the suite's compile. With TSE3GNC_SANITIZE_TRAP (clang) a failed UBSan check is a
  # trap instead of a call to the UBSan runtime with its message (the same checks; 17 % less compile): under
  # ASan (ASAN_OPTIONS=handle_sigill=1, as make sanitize sets) it is reported as "AddressSanitizer: ILL"
  # with the stack of the check. docs/benchmarks.md, "Test-suite cost, fourth session".
  set(_sanitizer_flags -fsanitize=address,undefined -fno-sanitize=object-size -fno-sanitize-recover=all
                       -fno-omit-frame-pointer)
  option(TSE3GNC_SANITIZE_TRAP "clang: UBSan checks trap (reported by ASan as ILL) instead of printing" ON)
  if(TSE3GNC_SANITIZE_TRAP AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    list(APPEND _sanitizer_flags -fsanitize-trap=undefined)
  endif()
  target_compile_options(tse3gnc_warnings INTERFACE ${_sanitizer_flags}
                                                    $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  target_link_options(tse3gnc_warnings INTERFACE -fsanitize=address,undefined)
endif()

# ---------------------------------------------------------------------------------------------------------
# The C interface (issue 17): tse3gnc::c, a small static library (cpp/src/c_api.cpp, header
# tse3gnc/c/tse3gnc.h) compiled without exceptions and RTTI; it uses no heap. C users need neither Eigen nor
# the C++ headers (the C++ link language is recorded in the export, so link with a C++-aware driver).
option(TSE3GNC_BUILD_C "Build the C interface library tse3gnc::c" ${_tse3gnc_build_default})
if(TSE3GNC_BUILD_C AND NOT SKBUILD)
  add_library(tse3gnc_c STATIC cpp/src/c_api.cpp)
  add_library(tse3gnc::c ALIAS tse3gnc_c)
  set_target_properties(tse3gnc_c PROPERTIES EXPORT_NAME c POSITION_INDEPENDENT_CODE ON)
  target_include_directories(tse3gnc_c PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include>
                                              $<INSTALL_INTERFACE:include>)
  target_link_libraries(tse3gnc_c PRIVATE $<BUILD_INTERFACE:tse3gnc> $<BUILD_INTERFACE:tse3gnc_warnings>)
  target_compile_options(tse3gnc_c PRIVATE -fno-exceptions -fno-rtti)
  target_compile_definitions(tse3gnc_c PRIVATE TSE3GNC_VERSION_STRING="${PROJECT_VERSION}"
                             TSE3GNC_VERSION_MAJOR=${PROJECT_VERSION_MAJOR} TSE3GNC_VERSION_MINOR=${PROJECT_VERSION_MINOR}
                             TSE3GNC_VERSION_PATCH=${PROJECT_VERSION_PATCH})
endif()

# ---------------------------------------------------------------------------------------------------------
if(TSE3GNC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB TSE3GNC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/cpp/test_*.cpp)
  # Precompiled header (issue 14): tests/cpp/test_pch.hpp (gtest, Eigen, the common library headers) is
  # compiled once, in tse3gnc_test_pch, and every test executable with the same flags reuses it (REUSE_FROM),
  # instead of each test file parsing those headers again. docs/benchmarks.md, "Test-suite cost".
  option(TSE3GNC_TEST_PCH "Precompile the common headers of the C++ tests" ON)
  if(TSE3GNC_TEST_PCH)
    file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/tse3gnc_test_pch.cpp CONTENT "// The precompiled header's own TU\n")
    add_library(tse3gnc_test_pch OBJECT ${CMAKE_BINARY_DIR}/tse3gnc_test_pch.cpp)
    target_include_directories(tse3gnc_test_pch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests/cpp)
    target_link_libraries(tse3gnc_test_pch PRIVATE tse3gnc::tse3gnc tse3gnc_warnings GTest::gtest)
    target_precompile_headers(tse3gnc_test_pch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests/cpp/test_pch.hpp)
  endif()
  # One executable per test file, or per group of files (cmake/TestGroups.cmake, -DTSE3GNC_TEST_GROUPS=ON).
  option(TSE3GNC_TEST_GROUPS "Compile the C++ test files in groups, one translation unit each" OFF)
  include(cmake/TestGroups.cmake)
  set(_groups "")
  set(_executables "")
  foreach(src IN LISTS TSE3GNC_TEST_SOURCES)
    get_filename_component(name ${src} NAME_WE)
    if(TSE3GNC_TEST_FILTER AND NOT name MATCHES "${TSE3GNC_TEST_FILTER}")
      continue()
    endif()
    set(group "")
    if(TSE3GNC_TEST_GROUPS)
      tse3gnc_test_group_of(${name} group)
    endif()
    if(group)
      list(APPEND _groups ${group})
      list(APPEND _group_${group} ${src})
    else()
      set(_exe_${name} ${src})
      list(APPEND _executables ${name})
    endif()
  endforeach()
  list(REMOVE_DUPLICATES _groups)
  set(_singles ${_executables})
  set(_executables "")
  foreach(entry IN LISTS TSE3GNC_TEST_GROUPS_LIST)  # (in the list's order: the costliest first)
    string(REGEX REPLACE ":.*" "" group "${entry}")
    if(NOT group IN_LIST _groups)
      continue()
    endif()
    set(_src ${CMAKE_BINARY_DIR}/test_groups/test_group_${group}.cpp)
    tse3gnc_write_test_group(${group} ${_src} ${_group_${group}})
    set(_exe_test_group_${group} ${_src})
    list(APPEND _executables test_group_${group})
    foreach(member IN LISTS _group_${group})  # (the members' links and flags go to the group)
      get_filename_component(member ${member} NAME_WE)
      list(APPEND _members_test_group_${group} ${member})
    endforeach()
  endforeach()
  list(APPEND _executables ${_singles})
  foreach(name IN LISTS _executables)
    add_executable(${name} ${_exe_${name}})
    set(members ${name} ${_members_${name}})
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests/cpp)
    target_link_libraries(${name} PRIVATE tse3gnc::tse3gnc tse3gnc_warnings GTest::gtest GTest::gtest_main)
    if(members MATCHES "(^|;)test_(c_api|float)(;|$)" AND TARGET tse3gnc_c)
      target_link_libraries(${name} PRIVATE tse3gnc_c)
    endif()
    if(name MATCHES "^test_no_exceptions")  # the embedded build (issue 17)
      target_compile_options(${name} PRIVATE -fno-exceptions -fno-rtti)
    elseif(TSE3GNC_TEST_PCH)  # (a header precompiled with exceptions cannot serve -fno-exceptions)
      target_precompile_headers(${name} REUSE_FROM tse3gnc_test_pch)
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endforeach()

  # Fuzzing (issue 17): libFuzzer targets over the parsers (tests/fuzz/fuzz_*.cpp), clang's sanitized build
  # only. Each ctest is a short run (FUZZ_RUNS executions from the checked-in seed corpus; new inputs go to
  # a scratch directory in the build tree, never into the corpus); `make fuzz` runs 1e6 each.
  set(TSE3GNC_FUZZ_RUNS 10000 CACHE STRING "Executions per fuzz target in its ctest")
  if(TSE3GNC_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    file(GLOB TSE3GNC_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/fuzz_*.cpp)
    foreach(src IN LISTS TSE3GNC_FUZZ_SOURCES)
      get_filename_component(name ${src} NAME_WE)
      if(TSE3GNC_TEST_FILTER AND NOT name MATCHES "${TSE3GNC_TEST_FILTER}")
        continue()
      endif()
      string(REPLACE "fuzz_" "" corpus ${name})
      add_executable(${name} ${src})
      target_link_libraries(${name} PRIVATE tse3gnc::tse3gnc tse3gnc_warnings)
      target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
      target_link_options(${name} PRIVATE -fsanitize=fuzzer)
      file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/${corpus})
      add_test(NAME fuzz.${corpus} COMMAND ${name} -runs=${TSE3GNC_FUZZ_RUNS} -seed=1 -max_len=4096 -timeout=10
                                           ${CMAKE_BINARY_DIR}/fuzz/${corpus}
                                           ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/corpus/${corpus})
      set_tests_properties(fuzz.${corpus} PROPERTIES TIMEOUT 300)
    endforeach()
  endif()
  # The filter model contract (filter/model_contract.hpp): a model missing a member must fail to compile
  # with a message naming it (syntax-only compiles of tests/cpp/contract/*.cpp).
  foreach(_case IN ITEMS missing_lift:lift missing_jacobian:ekf_transition)
    string(REPLACE ":" ";" _pair ${_case})
    list(GET _pair 0 _file)
    list(GET _pair 1 _member)
    add_test(NAME filter.contract.${_file}
             COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -fsyntax-only -I${CMAKE_CURRENT_SOURCE_DIR}/cpp/include
                     -I${EIGEN3_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/tests/cpp/contract/${_file}.cpp)
    set_tests_properties(filter.contract.${_file} PROPERTIES PASS_REGULAR_EXPRESSION
                                                             "filter model: missing `[^`]*${_member}")
  endforeach()

  # Embedding: install into a staging prefix, then build cpp/examples against it as an outside project (with
  # the same compiler; in a sanitized build, with the sanitizers too).
  if(TSE3GNC_INSTALL)
    set(_stage ${CMAKE_BINARY_DIR}/stage)
    # In a sanitized build the examples take this build's type and flags too (Debug, -O1 -g1: issue 14, a
    # Release -O3 compile of the C example's C++ reference under ASan was the longest ctest).
    set(_example_options -DCMAKE_PREFIX_PATH=${_stage} -DCMAKE_BUILD_TYPE=Release
                         -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER})
    if(TSE3GNC_SANITIZE)
      list(JOIN _sanitizer_flags " " _flags)
      set(_example_options -DCMAKE_PREFIX_PATH=${_stage} -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
                           -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} "-DCMAKE_CXX_FLAGS=${CMAKE_CXX_FLAGS} ${_flags}"
                           "-DCMAKE_CXX_FLAGS_DEBUG=${CMAKE_CXX_FLAGS_DEBUG}" "-DCMAKE_C_FLAGS_DEBUG=${CMAKE_CXX_FLAGS_DEBUG}")
    endif()
    add_test(NAME embed.install COMMAND ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${_stage})
    # The embedding tests compile an outside project (the C example's C++ reference is a whole closed loop:
    # the longest ctest): COST makes ctest start them first, alongside the unit tests, not last alone.
    set_tests_properties(embed.install PROPERTIES FIXTURES_SETUP staged COST 10000)
    add_test(NAME embed.example
             COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/cpp/examples
                     ${CMAKE_BINARY_DIR}/example --build-generator ${CMAKE_GENERATOR}
                     --build-options ${_example_options}
                     --test-command tse3gnc_example)
    set_tests_properties(embed.example PROPERTIES FIXTURES_REQUIRED staged TIMEOUT 600 COST 1000)
    # The C interface from a pure C program, against the C++ loop (cpp/examples/c).
    if(TARGET tse3gnc_c)
      set(_c_example_options ${_example_options})
      if(CMAKE_CXX_COMPILER MATCHES "clang[+][+]")
        string(REPLACE "clang++" "clang" _c_compiler ${CMAKE_CXX_COMPILER})
        list(APPEND _c_example_options -DCMAKE_C_COMPILER=${_c_compiler})
      elseif(CMAKE_CXX_COMPILER MATCHES "g[+][+]")
        string(REPLACE "g++" "gcc" _c_compiler ${CMAKE_CXX_COMPILER})
        list(APPEND _c_example_options -DCMAKE_C_COMPILER=${_c_compiler})
      endif()
      if(TSE3GNC_SANITIZE)
        list(APPEND _c_example_options "-DCMAKE_C_FLAGS=${CMAKE_CXX_FLAGS} ${_flags}")
      endif()
      add_test(NAME embed.c_example
               COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/cpp/examples/c
                       ${CMAKE_BINARY_DIR}/c_example --build-generator ${CMAKE_GENERATOR}
                       --build-options ${_c_example_options}
                       --test-command ${CMAKE_CTEST_COMMAND} --output-on-failure)
      set_tests_properties(embed.c_example PROPERTIES FIXTURES_REQUIRED staged TIMEOUT 600 COST 5000)
    endif()
  endif()

  # BUILD_TESTING=OFF: a fresh configure, build and install of this tree compiles nothing and installs the
  # package (cmake/check_no_testing.cmake).
  add_test(NAME build.no_testing
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_BINARY_DIR}/no_testing -DGENERATOR=${CMAKE_GENERATOR}
                   -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_no_testing.cmake)
  set_tests_properties(build.no_testing PROPERTIES TIMEOUT 300)
endif()

# ---------------------------------------------------------------------------------------------------------
# Code compiled for this machine's CPU (the benchmarks; the module with TSE3GNC_NATIVE). GCC 12 reports false
# positives inside Eigen's packet code that depend on the CPU: (maybe-)uninitialized in its AVX-512
# intrinsics, array-bounds (and its stringop relatives) with AVX2 only on an AMD EPYC, reached from
# control/tracking.hpp (issue 14). A build must not fail on the CPU it meets, so these warnings are off for
# these targets (the same code builds with them as errors in the test suite). TSE3GNC_MARCH checks another
# CPU's build on this one, e.g. -DTSE3GNC_MARCH=haswell or znver3; x86-64 builds without wide vectors.
set(TSE3GNC_MARCH native CACHE STRING "-march= of the benchmarks and of the module with TSE3GNC_NATIVE")
set(TSE3GNC_MARCH_FLAGS -march=${TSE3GNC_MARCH} -Wno-uninitialized
    "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized;-Wno-array-bounds;-Wno-stringop-overflow;-Wno-stringop-overread>")
if(TSE3GNC_BUILD_BENCH)
  file(GLOB TSE3GNC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/bench/bench_*.cpp)
  foreach(src IN LISTS TSE3GNC_BENCH_SOURCES)
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp/bench)
    target_link_libraries(${name} PRIVATE tse3gnc::tse3gnc tse3gnc_warnings)
    target_compile_options(${name} PRIVATE -O3 ${TSE3GNC_MARCH_FLAGS})
  endforeach()
endif()

# ---------------------------------------------------------------------------------------------------------
if(TSE3GNC_BUILD_PYTHON OR SKBUILD)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  file(GLOB TSE3GNC_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bindings/*.cpp)
  pybind11_add_module(_core ${TSE3GNC_BINDING_SOURCES})
  target_include_directories(_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bindings)
  target_link_libraries(_core PRIVATE tse3gnc::tse3gnc tse3gnc_warnings)
  target_compile_options(_core PRIVATE -O3)
  if(TSE3GNC_NATIVE)
    target_compile_options(_core PRIVATE ${TSE3GNC_MARCH_FLAGS})  # as above
  endif()
  if(SKBUILD)
    install(TARGETS _core LIBRARY DESTINATION tse3gnc)
    # The built-in scenarios travel with the package (tse3gnc/scenarios/*.toml and their data files).
    install(DIRECTORY scenarios/ DESTINATION tse3gnc/scenarios)
  else()
    # Developer builds: the module lands in <build>/python/tse3gnc; set TSE3GNC_CORE_DIR to that folder.
    set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/tse3gnc)
  endif()
endif()

# ---------------------------------------------------------------------------------------------------------
if(TSE3GNC_INSTALL AND NOT SKBUILD)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  install(DIRECTORY cpp/include/tse3gnc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS tse3gnc EXPORT tse3gncTargets)
  if(TARGET tse3gnc_c)
    install(TARGETS tse3gnc_c EXPORT tse3gncTargets)
  endif()
  install(EXPORT tse3gncTargets NAMESPACE tse3gnc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tse3gnc)
  configure_package_config_file(cmake/tse3gncConfig.cmake.in ${CMAKE_BINARY_DIR}/tse3gncConfig.cmake
                                INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tse3gnc)
  # Header-only: the version file is architecture independent.
  write_basic_package_version_file(${CMAKE_BINARY_DIR}/tse3gncConfigVersion.cmake COMPATIBILITY SameMinorVersion
                                   ARCH_INDEPENDENT)
  install(FILES ${CMAKE_BINARY_DIR}/tse3gncConfig.cmake ${CMAKE_BINARY_DIR}/tse3gncConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tse3gnc)
endif()
