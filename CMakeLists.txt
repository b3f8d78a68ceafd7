cmake_minimum_required(VERSION 3.25)
project(frictris VERSION 1.2.0 LANGUAGES C)

# ---------------------------------------------------------------- options
option(FRICTRIS_WERROR "Treat warnings as errors (CI)" OFF)
option(FRICTRIS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FRICTRIS_TESTS "Build the test suite" ON)
option(FRICTRIS_FUZZ "Build the libFuzzer targets (clang; implies ASan + UBSan)" OFF)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# The warning set of DEVELOPERS.md, and no floating-point contraction:
# bit-reproducible binary64 arithmetic is part of the spec (MODEL.md R10).
set(FRICTRIS_C_FLAGS
    -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Wstrict-prototypes
    -ffp-contract=off)
if(FRICTRIS_WERROR)
  list(APPEND FRICTRIS_C_FLAGS -Werror)
endif()
if(FRICTRIS_SANITIZE)
  list(APPEND FRICTRIS_C_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
       -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
if(FRICTRIS_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FRICTRIS_FUZZ needs clang (libFuzzer): configure with CC=clang")
  endif()
  # Coverage instrumentation everywhere; the fuzz binaries link libFuzzer.
  list(APPEND FRICTRIS_C_FLAGS -fsanitize=fuzzer-no-link,address,undefined
       -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(${FRICTRIS_C_FLAGS})
# POSIX 2008 with XSI (mkstemp, fdopen, realpath, clock_gettime, isatty).
add_compile_definitions(_XOPEN_SOURCE=700)

find_package(GSL REQUIRED)
find_package(PNG REQUIRED)
# GMP: the exact arithmetic of precision = exact (MODEL.md R15).
find_path(GMP_INCLUDE_DIR gmp.h REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)
find_library(MATH_LIBRARY m)

# ---------------------------------------------------------------- library
add_library(frictris_core STATIC
  src/error.c
  src/lattice.c
  src/rng.c
  src/deposit.c
  src/loads.c
  src/tap.c
  src/scene.c
  src/map.c
  src/drawlog.c
  src/vectors.c
  src/verify.c
  src/fast.c
  src/precision.c
  src/fit.c
  src/sweep.c
  src/analysis.c
  src/render.c)
target_include_directories(frictris_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(frictris_core PRIVATE ${GMP_INCLUDE_DIR})
target_link_libraries(frictris_core PUBLIC GSL::gsl PNG::PNG ${GMP_LIBRARY} ${MATH_LIBRARY})

# ---------------------------------------------------------------- program
add_library(frictris_cli STATIC src/cli.c src/cli_util.c src/cli_sweep.c src/cli_fit.c src/cli_paper.c src/cli_render.c)
target_link_libraries(frictris_cli PUBLIC frictris_core)
# frictris verify's default folder of vectors: this source tree's.
target_compile_definitions(frictris_cli PRIVATE
  FT_VECTORS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/spec/vectors")
add_executable(frictris src/main.c)
target_link_libraries(frictris PRIVATE frictris_cli)

# ---------------------------------------------------------------- tests
if(FRICTRIS_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)
