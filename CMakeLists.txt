cmake_minimum_required(VERSION 3.22)
project(LASS VERSION 0.1.0 LANGUAGES CXX)

# LASS — Launch and Abort Simulation for Spacecraft (D2-118387-1A), as a service.
# Layering: core (Eigen only) <- api <- storage <- server; cli on all of them.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LASS_WERROR "Treat compiler warnings as errors" OFF)
option(LASS_BUILD_TESTS "Build the test suite" ON)
option(LASS_BUILD_BENCHMARKS "Build the Google Benchmark executables" ON)
# lass_core with link-time optimisation, results bit-identical: GCC's ~2.5 % fewer instructions
# per minor cycle (docs/performance.md, fourth round); Clang's full LTO by lld ~11 % less time
# than GCC's build (eleventh round). Each executable's link takes a few seconds longer.
option(LASS_CORE_LTO "Build lass_core with link-time optimisation (GCC; Clang: full LTO, lld)" ON)
option(LASS_FUZZ "Build the libFuzzer targets in fuzz/ (clang++ only; docs/fuzzing.md)" OFF)
set(LASS_SANITIZE "" CACHE STRING
    "Sanitizers for every target, e.g. address,undefined (empty: none; docs/fuzzing.md)")

add_compile_options(-Wall -Wextra -Wpedantic)
# No fused multiply-add, at run time nor in the compiler's constant folding, so that GCC and Clang
# builds give the same bytes. Clang's default (on) writes a * b + c as one contractible operation
# even for a processor without FMA, runs it unfused, but folds it fused where the operands are
# constants: ATMOS3's pressure at 100 km (a cancellation in its layer integral) came out 6 ulp
# off the run-time value. GCC's ISO C++ mode is already off.
add_compile_options(-ffp-contract=off)
include(cmake/tuning.cmake)  # -mtune for the build machine (LASS_TUNE): same results, faster
if(LASS_WERROR)
  add_compile_options(-Werror)
endif()

# Sanitizers apply to every library and executable, so a finding anywhere stops the process
# (UBSan included: no recovery). The fuzz targets also need libFuzzer's coverage instrumentation
# in the libraries they call; the -fsanitize=fuzzer link is in fuzz/CMakeLists.txt.
if(LASS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LASS_FUZZ needs clang++ (-DCMAKE_CXX_COMPILER=clang++); "
                        "the compiler is ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(NOT LASS_SANITIZE)
    set(LASS_SANITIZE address,undefined)
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(LASS_SANITIZE)
  add_compile_options(-fsanitize=${LASS_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${LASS_SANITIZE})
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC's sanitizer instrumentation makes -Wmaybe-uninitialized fire falsely (boost::optional
    # in Boost.Beast's parser); the normal build keeps the warning.
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

# The code version recorded with every run (git describe, or the project version).
execute_process(
  COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  OUTPUT_VARIABLE LASS_GIT_DESCRIBE
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT LASS_GIT_DESCRIBE)
  set(LASS_GIT_DESCRIBE "unknown")
endif()
set(LASS_CODE_VERSION "${PROJECT_VERSION}+${LASS_GIT_DESCRIBE}")
set(LASS_DATA_DIR "${CMAKE_SOURCE_DIR}/data")

add_subdirectory(core)
add_subdirectory(api)
add_subdirectory(storage)
add_subdirectory(server)
add_subdirectory(cli)
add_subdirectory(web)
include(cmake/packaging.cmake)  # install rules and `cpack -G DEB`
if(LASS_FUZZ)
  add_subdirectory(fuzz)
endif()

if(LASS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LASS_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
