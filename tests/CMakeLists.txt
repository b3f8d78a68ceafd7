# The test suite under ctest, with labels (README, "Tests"):
#   unit/      one Check suite per module; they may use the private headers
#              of the module they test (src/), as support/ does
#   property/  invariants over random scenes; determinism across processes
#   engines/   the fast engine against the reference one (R14)
#   cli/       the program: commands, messages, exit statuses, files
#   api/       the installed headers alone, and three consumers (install.sh)
#   reference/ the outputs of an independent implementation, byte for byte
#   and the vectors, the layers' dependencies (layers.sh), the fuzz corpora
#   (fuzz/), the benchmark's smoke run.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CHECK REQUIRED IMPORTED_TARGET check)

add_library(frictris_testsupport STATIC support/support.c support/fast_support.c)
frictris_target(frictris_testsupport)
target_include_directories(frictris_testsupport PUBLIC support ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(frictris_testsupport PUBLIC frictris_model frictris_exact frictris_io
                      frictris_analysis frictris_render frictris_conformance PkgConfig::CHECK)
target_compile_definitions(frictris_testsupport PUBLIC
  FT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

# frictris_check_test(DIR/NAME LABEL [LIBS...]): tests/DIR/NAME.c is one
# Check suite.
function(frictris_check_test path label)
  get_filename_component(name ${path} NAME)
  add_executable(${name} ${path}.c)
  frictris_target(${name})
  target_link_libraries(${name} PRIVATE frictris_testsupport ${ARGN})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${label}" TIMEOUT 300)
endfunction()

frictris_check_test(unit/test_lattice unit)
frictris_check_test(unit/test_rng unit)
frictris_check_test(unit/test_deposit unit)
frictris_check_test(unit/test_loads unit)
frictris_check_test(unit/test_tap unit)
frictris_check_test(unit/test_resume unit)
frictris_check_test(unit/test_scene unit)
frictris_check_test(unit/test_map unit)
frictris_check_test(unit/test_io unit)
frictris_check_test(unit/test_number unit)
frictris_check_test(unit/test_fit unit)
frictris_check_test(unit/test_plan unit)
frictris_check_test(unit/test_analysis unit)
frictris_check_test(unit/test_mobility unit)
frictris_check_test(unit/test_precision unit)
frictris_check_test(unit/test_exact_memory unit)
frictris_check_test(unit/test_verify vectors)
frictris_check_test(unit/test_conform conform)
frictris_check_test(property/test_properties property)
frictris_check_test(property/test_extremes property)
frictris_check_test(engines/test_fast "fast;property")
frictris_check_test(cli/test_cli cli frictris_cli)

# R6: the project's MT19937 against GSL's gsl_rng_mt19937; the one test
# that links GSL itself.
find_package(GSL REQUIRED)
frictris_check_test(unit/test_rng_gsl unit GSL::gsl)

# Error paths, with allocation failures injected through link-time wrappers.
frictris_check_test(unit/test_errors unit frictris_cli)
target_sources(test_errors PRIVATE support/failalloc.c)
target_link_options(test_errors PRIVATE -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free)

# Pictures (render.h), with allocation failures injected as in test_errors
# (libpng's and zlib's allocations go through render.c).
frictris_check_test(unit/test_render unit)
target_sources(test_render PRIVATE support/failalloc.c)
target_link_options(test_render PRIVATE -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free)

# The fits under allocation failure with GSL's default error handler (which
# aborts): GSL linked statically, so that the wrappers reach its mallocs.
find_library(GSL_STATIC NAMES libgsl.a)
find_library(GSLCBLAS_STATIC NAMES libgslcblas.a)
if(GSL_STATIC AND GSLCBLAS_STATIC)
  add_executable(test_fit_nomem unit/test_fit_nomem.c support/failalloc.c)
  frictris_target(test_fit_nomem)
  target_include_directories(test_fit_nomem PRIVATE support)
  target_link_libraries(test_fit_nomem PRIVATE
    $<TARGET_FILE:frictris_analysis> $<TARGET_FILE:frictris_io> $<TARGET_FILE:frictris_model>
    ${GSL_STATIC} ${GSLCBLAS_STATIC} PkgConfig::CHECK m)
  add_dependencies(test_fit_nomem frictris_analysis frictris_io frictris_model)
  target_include_directories(test_fit_nomem PRIVATE ${PROJECT_SOURCE_DIR}/src/include
                             ${PROJECT_BINARY_DIR}/include)
  target_link_options(test_fit_nomem PRIVATE
    -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free,--wrap=gsl_matrix_alloc
    -Wl,--wrap=gsl_multifit_nlinear_alloc,--wrap=gsl_multifit_nlinear_covar)
  add_test(NAME test_fit_nomem COMMAND test_fit_nomem)
  # GSL leaks inside its own constructors when an allocation fails (the
  # test tells those apart and counts frictris's blocks itself): no
  # LeakSanitizer report at exit.
  set_tests_properties(test_fit_nomem PROPERTIES LABELS unit TIMEOUT 300
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()

# The argument contract of every exported function (tests/contract): its
# NULL cases generated at build time from the installed headers; the build
# fails if an exported function has no case.  The installed headers alone
# (no private header, no test support).
file(GLOB contract_headers ${PROJECT_SOURCE_DIR}/src/include/frictris/*.h)
set(contract_gen ${CMAKE_CURRENT_BINARY_DIR}/contract/contract_gen.c)
add_custom_command(OUTPUT ${contract_gen}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/contract
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/contract/gen_contract.py ${contract_gen}
          ${CMAKE_CURRENT_SOURCE_DIR}/contract/test_contract.c
          ${PROJECT_SOURCE_DIR}/src/include/frictris ${PROJECT_BINARY_DIR}/include/frictris
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/contract/gen_contract.py
          ${CMAKE_CURRENT_SOURCE_DIR}/contract/test_contract.c ${contract_headers}
          ${PROJECT_BINARY_DIR}/include/frictris/version.h
  COMMENT "Generating the argument-contract cases from the installed headers")
set_source_files_properties(${contract_gen} PROPERTIES HEADER_FILE_ONLY ON)
add_executable(test_contract contract/test_contract.c ${contract_gen})
frictris_target(test_contract)
target_include_directories(test_contract PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/contract)
target_link_libraries(test_contract PRIVATE frictris_model frictris_exact frictris_io
                      frictris_analysis frictris_render frictris_conformance PkgConfig::CHECK)
add_test(NAME api/contract COMMAND test_contract)
set_tests_properties(api/contract PROPERTIES LABELS "unit;api" TIMEOUT 300)

# Every rule R1-R15 of spec/MODEL.md is named by at least one test.
add_test(NAME spec/rules-have-tests
  COMMAND ${CMAKE_COMMAND} -DSPEC=${PROJECT_SOURCE_DIR}/spec/MODEL.md
          -DTESTS=${CMAKE_CURRENT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/spec_coverage.cmake)
set_tests_properties(spec/rules-have-tests PROPERTIES LABELS "unit")
add_test(NAME spec/estimators-have-tests
  COMMAND ${CMAKE_COMMAND} -DSPEC=${PROJECT_SOURCE_DIR}/spec/ANALYSIS.md
          -DTESTS=${CMAKE_CURRENT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/spec_coverage.cmake)
set_tests_properties(spec/estimators-have-tests PROPERTIES LABELS "unit")

# The layers' dependency rules, from the libraries' symbols (nm).
add_test(NAME layers/symbols
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layers.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_C_COMPILER})
set_tests_properties(layers/symbols PROPERTIES LABELS "unit" TIMEOUT 120)

# Every file of tests/reference/ (computed by an independent implementation,
# see tests/reference/PROVENANCE.md) reproduced byte for byte, by both engines.
file(GLOB reference_outputs RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/reference
     ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.csv
     ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.map
     ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.loads-*.txt)
foreach(f IN LISTS reference_outputs)
  foreach(engine ref fast)
    set(test reference/${f})
    set(labels reference)
    if(engine STREQUAL "fast")
      set(test reference-fast/${f})
      set(labels "reference;fast")
    endif()
    add_test(NAME ${test}
      COMMAND ${CMAKE_COMMAND} -DFRICTRIS=$<TARGET_FILE:frictris>
              -DREF=${CMAKE_CURRENT_SOURCE_DIR}/reference
              -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${test}-out -DFILE=${f} -DENGINE=${engine}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/reference.cmake)
    set_tests_properties(${test} PROPERTIES LABELS "${labels}" TIMEOUT 300)
  endforeach()
endforeach()

# frictris_script_test(NAME LABEL TIMEOUT SCRIPT ARGS...): a program-level
# script, run with the program first.
function(frictris_script_test name label timeout script)
  add_test(NAME ${name} COMMAND ${script} $<TARGET_FILE:frictris> ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "${label}" TIMEOUT ${timeout})
endfunction()

set(T ${CMAKE_CURRENT_SOURCE_DIR})
frictris_script_test(cli/program cli 300 ${T}/cli/cli_program.sh ${T}/data)
frictris_script_test(cli/bad-inputs cli 300 ${T}/cli/bad_inputs.sh ${T}/bad-inputs)
frictris_script_test(cli/render cli 300 ${T}/cli/render_program.sh ${T}/data)
frictris_script_test(cli/sweep cli 600 ${T}/cli/sweep.sh)
frictris_script_test(cli/sweep-integrity cli 300 ${T}/cli/sweep_integrity.sh)
# A FIFO, a device or a folder where a vectors folder holds a file: verify
# and conform refuse it at once (issue 22: they hung).
frictris_script_test(cli/nonregular cli 120 ${T}/cli/nonregular.sh ${PROJECT_SOURCE_DIR}/spec/vectors)
# vectors' temporary folder: a killed run's removed by the next, a full disk
# reported at the vector's file with its reason (issue 22).
frictris_script_test(cli/vectors-temp cli 120 ${T}/cli/vectors_temp.sh ${PROJECT_SOURCE_DIR}/spec/vectors)
frictris_script_test(cli/hostile cli 300 ${T}/cli/hostile.sh)
# Processes and signals (issue 22): children end with the program, the
# signal policy, errno classes, one message per failure, conform's fork
# failure (as nobody, through setpriv and prlimit, when run as root).
frictris_script_test(cli/processes cli 300 ${T}/cli/processes.sh)
frictris_script_test(cli/fit cli 300 ${T}/cli/fit.sh)
frictris_script_test(cli/plan cli 60 ${T}/cli/plan.sh)
frictris_script_test(cli/exact-memory cli 300 ${T}/cli/exact_memory.sh)
frictris_script_test(cli/help cli 60 ${T}/cli/help.sh)
frictris_script_test(cli/checkpoint cli 600 ${T}/cli/checkpoint.sh
                     ${PROJECT_SOURCE_DIR}/spec/vectors)
# A checkpointed run's locks (a second process refused), its trace never cut
# before tap 0, umask 0222 (issue 22); and two processes on one run, 40
# times under random delays and signals.
frictris_script_test(cli/run-locks cli 120 ${T}/cli/run_locks.sh)
frictris_script_test(cli/run-concurrency cli 300 ${T}/cli/run_concurrency.sh)
# A sweep sharded under GNU parallel, killed with SIGKILL midway, rerun,
# merged and compared with a single sweep (label parallel: the default
# preset only; Debian's parallel package, .ci/install-deps).
frictris_script_test(cluster/parallel parallel 600 ${T}/cluster/parallel.sh ${T}/data/cluster)
# The same sweep as a SLURM job array of 4 tasks on a single-node cluster
# started for the test (tests/cluster/slurm_cluster.sh; root, Debian's
# slurm-wlm and munge), a task requeued mid-run, the merge job's folder
# compared with a single sweep (label slurm: the default preset only).
frictris_script_test(cluster/slurm slurm 600 ${T}/cluster/slurm.sh ${T}/data/cluster)
set_tests_properties(cluster/slurm PROPERTIES RUN_SERIAL TRUE)
frictris_script_test(paper/tiny paper 600 ${T}/cli/paper.sh)
frictris_script_test(property/determinism property 300 ${T}/property/determinism.sh)
frictris_script_test(conform/program "conform;cli" 300 ${T}/cli/conform.sh
                     ${PROJECT_SOURCE_DIR}/spec/vectors)
# The worked example of tests/conform/python/ through frictris conform
# (label python: the default preset only; its time is Python's, and the
# sanitizer builds check conform itself through conform/program).
# (python3 is Debian's; without it the tests fail and say so.)
frictris_script_test(conform/python "conform;python" 900 ${T}/conform/conform_python.sh
                     ${PROJECT_SOURCE_DIR}/spec/vectors full)
frictris_script_test(conform/misreadings "conform;python" 900 ${T}/conform/conform_python.sh
                     ${PROJECT_SOURCE_DIR}/spec/vectors misreadings)
frictris_script_test(vectors/verify vectors 300 ${T}/verify.sh ${PROJECT_SOURCE_DIR}/spec/vectors)
frictris_script_test(vectors/verify-fast "vectors;fast" 300 ${T}/verify.sh
                     ${PROJECT_SOURCE_DIR}/spec/vectors fast)

# The test vectors of spec/vectors/: regenerated and compared byte for byte.
add_test(NAME vectors/regenerate
  COMMAND ${CMAKE_COMMAND} -DFRICTRIS=$<TARGET_FILE:frictris> -DVECTORS=${PROJECT_SOURCE_DIR}/spec/vectors
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/vectors-out -DMODE=check
          -P ${CMAKE_CURRENT_SOURCE_DIR}/vectors.cmake)
set_tests_properties(vectors/regenerate PROPERTIES LABELS "vectors" TIMEOUT 300)
# spec/vectors/README.md's tables of trajectories and loads cases are those of
# trajectories.json and loads.json (make vectors rewrites them).
add_test(NAME vectors/readme
  COMMAND ${CMAKE_COMMAND} -DVECTORS=${PROJECT_SOURCE_DIR}/spec/vectors -DMODE=check
          -P ${CMAKE_CURRENT_SOURCE_DIR}/vectors_readme.cmake)
set_tests_properties(vectors/readme PROPERTIES LABELS "vectors" TIMEOUT 60)

# Installed, static and shared: the headers alone compile the API suite, and
# three consumers (find_package, pkg-config, plain cc) run the default scene
# and write the trace `frictris run` writes (tests/install.sh).
foreach(kind static shared)
  add_test(NAME install/${kind}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install.sh ${kind} ${PROJECT_SOURCE_DIR}
            ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install-${kind} ${CMAKE_C_COMPILER})
  set_tests_properties(install/${kind} PROPERTIES LABELS "install" TIMEOUT 900
                       RUN_SERIAL TRUE)
endforeach()

# The benchmark (make bench): not a test of speed.  Its --quick smoke run
# keeps it building and running (label bench).
add_executable(frictris_bench bench.c)
frictris_target(frictris_bench)
target_link_libraries(frictris_bench PRIVATE frictris_testsupport)
add_test(NAME bench/quick COMMAND frictris_bench --quick --program $<TARGET_FILE:frictris>)
set_tests_properties(bench/quick PROPERTIES LABELS "bench" TIMEOUT 300)
# tests/accuracy.sh on tiny boxes (its numbers mean nothing): the script runs,
# and its tables have measured rows (a standard deviation over groups).
add_test(NAME bench/accuracy-quick COMMAND bash -c
  "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/accuracy-quick' && bash '${CMAKE_CURRENT_SOURCE_DIR}/accuracy.sh' '$<TARGET_FILE:frictris>' '${CMAKE_CURRENT_BINARY_DIR}/accuracy-quick' --quick 2>/dev/null | grep -E '^[|] rho_inf at w_c = inf [|] 300 [|] 1 [|] 4 [|] [0-9]'")
set_tests_properties(bench/accuracy-quick PROPERTIES LABELS "bench" TIMEOUT 300)

# spec/ANALYSIS.md implemented a second time from the spec alone (Python,
# numpy, scipy), compared table by table; and the estimators' known answers
# and coverage on synthetic sweeps (label python: the default preset only).
add_subdirectory(analysis2)
add_subdirectory(known)

# Issue 22, bug 5: every format the libraries write, through the public API,
# under de_DE.UTF-8 and fr_FR.UTF-8 (decimal comma) has the C locale's bytes
# and reads back (FORMATS.md section 0, "Locale"); a missing locale fails
# (.ci/install-deps generates both).
add_executable(locale_formats locale.c)
frictris_target(locale_formats)
target_link_libraries(locale_formats PRIVATE frictris_conformance frictris_analysis frictris_io
                      frictris_model m)
add_test(NAME locale/formats COMMAND locale_formats)
set_tests_properties(locale/formats PROPERTIES LABELS "unit" TIMEOUT 120)
