# The test suite: Check unit and property tests, the independent reference
# files, and program-level tests, all under ctest with labels.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CHECK REQUIRED IMPORTED_TARGET check)

add_library(frictris_testsupport STATIC support.c)
target_link_libraries(frictris_testsupport PUBLIC frictris_core PkgConfig::CHECK)
target_compile_definitions(frictris_testsupport PUBLIC
  FT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

# frictris_check_test(NAME LABEL): tests/NAME.c is one Check suite.
function(frictris_check_test name label)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE frictris_testsupport ${ARGN})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${label}" TIMEOUT 300)
endfunction()

frictris_check_test(test_lattice unit)
frictris_check_test(test_rng unit)
frictris_check_test(test_deposit unit)
frictris_check_test(test_loads unit)
frictris_check_test(test_tap unit)
frictris_check_test(test_scene unit)
frictris_check_test(test_map unit)
frictris_check_test(test_properties property)
frictris_check_test(test_cli cli frictris_cli)
frictris_check_test(test_verify vectors)
frictris_check_test(test_fit unit)
frictris_check_test(test_analysis unit)
frictris_check_test(test_fast "fast;property")
frictris_check_test(test_precision unit)
frictris_check_test(test_extremes property)

# Every file of tests/reference/ (computed by an independent implementation,
# see tests/reference/PROVENANCE.md) reproduced byte for byte.
file(GLOB reference_outputs RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/reference
     ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.csv
     ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.map
     ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.loads-*.txt)
foreach(f IN LISTS reference_outputs)
  add_test(NAME reference/${f}
    COMMAND ${CMAKE_COMMAND} -DFRICTRIS=$<TARGET_FILE:frictris>
            -DREF=${CMAKE_CURRENT_SOURCE_DIR}/reference
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/reference-out -DFILE=${f}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/reference.cmake)
  set_tests_properties(reference/${f} PROPERTIES LABELS "reference" TIMEOUT 300)
  # the same file from the fast engine (MODEL.md R14)
  add_test(NAME reference-fast/${f}
    COMMAND ${CMAKE_COMMAND} -DFRICTRIS=$<TARGET_FILE:frictris>
            -DREF=${CMAKE_CURRENT_SOURCE_DIR}/reference
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/reference-fast-out -DFILE=${f} -DENGINE=fast
            -P ${CMAKE_CURRENT_SOURCE_DIR}/reference.cmake)
  set_tests_properties(reference-fast/${f} PROPERTIES LABELS "reference;fast" TIMEOUT 300)
endforeach()

# Program-level checks of the issue's "Done when" and of exit statuses.
add_test(NAME cli/program COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_program.sh
         $<TARGET_FILE:frictris> ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(cli/program PROPERTIES LABELS "cli" TIMEOUT 300)

# Every rule R1..R13 of spec/MODEL.md is named by at least one test.
add_test(NAME spec/rules-have-tests
  COMMAND ${CMAKE_COMMAND} -DSPEC=${PROJECT_SOURCE_DIR}/spec/MODEL.md
          -DTESTS=${CMAKE_CURRENT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/spec_coverage.cmake)
set_tests_properties(spec/rules-have-tests PROPERTIES LABELS "unit")

# Error paths, with allocation failures injected through link-time wrappers.
frictris_check_test(test_errors unit frictris_cli)
target_sources(test_errors PRIVATE failalloc.c)
target_link_options(test_errors PRIVATE
  -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free,--wrap=gsl_rng_alloc)

# The catalogue of bad inputs: exact exit status and stderr for each
# (tests/bad-inputs/CATALOGUE).
add_test(NAME cli/bad-inputs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs.sh $<TARGET_FILE:frictris> ${CMAKE_CURRENT_SOURCE_DIR}/bad-inputs)
set_tests_properties(cli/bad-inputs PROPERTIES LABELS "cli" TIMEOUT 300)

# The test vectors of spec/vectors/: regenerated and compared byte for byte.
add_test(NAME vectors/regenerate
  COMMAND ${CMAKE_COMMAND} -DFRICTRIS=$<TARGET_FILE:frictris> -DVECTORS=${PROJECT_SOURCE_DIR}/spec/vectors
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/vectors-out -DMODE=check
          -P ${CMAKE_CURRENT_SOURCE_DIR}/vectors.cmake)
set_tests_properties(vectors/regenerate PROPERTIES LABELS "vectors" TIMEOUT 300)
add_test(NAME vectors/verify COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/verify.sh
         $<TARGET_FILE:frictris> ${PROJECT_SOURCE_DIR}/spec/vectors)
set_tests_properties(vectors/verify PROPERTIES LABELS "vectors" TIMEOUT 300)
add_test(NAME vectors/verify-fast COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/verify.sh
         $<TARGET_FILE:frictris> ${PROJECT_SOURCE_DIR}/spec/vectors fast)
set_tests_properties(vectors/verify-fast PROPERTIES LABELS "vectors;fast" TIMEOUT 300)

# Pictures (src/render.h), with allocation failures injected as in
# test_errors (libpng's and zlib's allocations go through render.c).
frictris_check_test(test_render unit)
target_sources(test_render PRIVATE failalloc.c)
target_link_options(test_render PRIVATE -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free)
add_test(NAME cli/render COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/render_program.sh
         $<TARGET_FILE:frictris> ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(cli/render PROPERTIES LABELS "cli" TIMEOUT 300)

# Sweeps: the seed rule, resuming after a kill, shards and merge.
add_test(NAME cli/sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep.sh $<TARGET_FILE:frictris>)
set_tests_properties(cli/sweep PROPERTIES LABELS "cli" TIMEOUT 600)

# frictris fit on a small real sweep (tests/fit.sh).
add_test(NAME cli/fit COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fit.sh $<TARGET_FILE:frictris>)
set_tests_properties(cli/fit PROPERTIES LABELS cli)

# The paper's reproduction, end to end on its tiny preset.
add_test(NAME paper/tiny COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paper.sh $<TARGET_FILE:frictris>)
set_tests_properties(paper/tiny PROPERTIES LABELS "paper" TIMEOUT 600)

# The benchmark (make bench): not a test of speed.  Its --quick smoke run
# keeps it building and running (label bench).
add_executable(frictris_bench bench.c)
target_link_libraries(frictris_bench PRIVATE frictris_core)
add_test(NAME bench/quick COMMAND frictris_bench --quick)
set_tests_properties(bench/quick PROPERTIES LABELS "bench" TIMEOUT 300)
# tests/accuracy.sh on tiny boxes (its numbers mean nothing): the script runs,
# and its tables have measured rows (a standard deviation over groups).
add_test(NAME bench/accuracy-quick COMMAND bash -c
  "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/accuracy-quick' && bash '${CMAKE_CURRENT_SOURCE_DIR}/accuracy.sh' '$<TARGET_FILE:frictris>' '${CMAKE_CURRENT_BINARY_DIR}/accuracy-quick' --quick 2>/dev/null | grep -E '^[|] rho_inf at w_c = inf [|] 300 [|] 1 [|] 4 [|] [0-9]'")
set_tests_properties(bench/accuracy-quick PROPERTIES LABELS "bench" TIMEOUT 300)
