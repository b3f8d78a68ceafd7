cmake_minimum_required(VERSION 3.25)
project(frictris VERSION 1.4.0 LANGUAGES C
        DESCRIPTION "Reference implementation of the friction Tetris model of granular compaction")

# The normative documents the code implements (FT_SPEC_VERSION and
# FT_FORMATS_VERSION of the generated frictris/version.h, from
# src/include/frictris/version.h.in).
set(FRICTRIS_SPEC_VERSION 1.3.0)    # spec/MODEL.md
set(FRICTRIS_FORMATS_VERSION 1.8.0) # spec/FORMATS.md
# The shared libraries' ABI version: bumped when an installed interface
# changes incompatibly.
set(FRICTRIS_SOVERSION 3)

# ---------------------------------------------------------------- options
option(BUILD_SHARED_LIBS "Build shared libraries (else static)" OFF)
option(FRICTRIS_WERROR "Treat warnings as errors (CI)" OFF)
option(FRICTRIS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FRICTRIS_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(FRICTRIS_FUZZ "Build the libFuzzer targets (clang; implies ASan + UBSan)" OFF)
option(FRICTRIS_PROGRAM "Build the frictris program" ${PROJECT_IS_TOP_LEVEL})
# The layers with a third-party dependency, each of which can be left out
# (a project that embeds the model needs none of GMP, GSL and libpng).
option(FRICTRIS_EXACT "Build frictris_exact (precision = exact; GMP)" ON)
option(FRICTRIS_ANALYSIS "Build frictris_analysis (the paper's fits; GSL)" ON)
option(FRICTRIS_RENDER "Build frictris_render (pictures; libpng)" ON)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
if(FRICTRIS_FUZZ AND NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FRICTRIS_FUZZ needs clang (libFuzzer): configure with CC=clang")
endif()
if(BUILD_SHARED_LIBS AND FRICTRIS_TESTS)
  # The unit tests look inside the libraries (their private headers and
  # functions), which a shared library hides; the shared build is tested by
  # the install tests' consumers and API suite (tests/install.sh, tests/api/).
  message(STATUS "frictris: BUILD_SHARED_LIBS=ON: the test suite needs the static build, off")
  set(FRICTRIS_TESTS OFF)
endif()

if(NOT (FRICTRIS_EXACT AND FRICTRIS_ANALYSIS AND FRICTRIS_RENDER))
  # the program and the test suite use every layer
  if(FRICTRIS_PROGRAM OR FRICTRIS_TESTS OR FRICTRIS_FUZZ)
    message(STATUS "frictris: a layer is left out: no program, tests or fuzzers")
  endif()
  set(FRICTRIS_PROGRAM OFF)
  set(FRICTRIS_TESTS OFF)
  set(FRICTRIS_FUZZ OFF)
endif()

include(GNUInstallDirs)

# frictris_target(TARGET): the warning set of the project's style guide and
# no floating-point contraction (bit-reproducible binary64 arithmetic is
# part of the spec, MODEL.md Conventions), as properties of the target.
# Every target of the project calls it: libraries, program, tests, fuzzers.
function(frictris_target target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Wstrict-prototypes -ffp-contract=off
    $<$<BOOL:${FRICTRIS_WERROR}>:-Werror>)
  # POSIX 2008 with XSI (mkstemp, fdopen, realpath, clock_gettime, isatty).
  target_compile_definitions(${target} PRIVATE _XOPEN_SOURCE=700)
  if(FRICTRIS_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined
                           -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined -fno-sanitize-recover=all)
  endif()
  if(FRICTRIS_FUZZ)
    # coverage instrumentation everywhere; the fuzz binaries link libFuzzer
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                           -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

add_subdirectory(src)

# ---------------------------------------------------------------- tests
if(FRICTRIS_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PROJECT_IS_TOP_LEVEL AND (FRICTRIS_TESTS OR FRICTRIS_FUZZ))
  add_subdirectory(fuzz)
endif()
