# spec_coverage.cmake - every rule of spec/MODEL.md is named by a test.
#
# cmake -DSPEC=<spec/MODEL.md> -DTESTS=<tests dir> -P spec_coverage.cmake
# A rule "## Rn ..." counts as tested when a Check test anywhere under
# tests/ is named after it, START_TEST(Rn_...) or START_TEST(Rn<letter>_...)
# (e.g. R11c_...), which is how the suites name their tests.
file(STRINGS "${SPEC}" headings REGEX "^## R[0-9]+ ")
file(GLOB_RECURSE sources "${TESTS}/*.c")
set(all "")
foreach(f IN LISTS sources)
  file(READ "${f}" text)
  string(APPEND all "${text}")
endforeach()
set(missing "")
list(LENGTH headings n)
foreach(h IN LISTS headings)
  string(REGEX MATCH "R[0-9]+" id "${h}")
  if(NOT all MATCHES "START_TEST\\(${id}[a-z]?_")
    list(APPEND missing "${id}")
  endif()
endforeach()
if(n LESS 15)
  message(FATAL_ERROR "spec/MODEL.md lists only ${n} rules (R1-R15 expected)")
endif()
if(missing)
  message(FATAL_ERROR "rules with no test naming them: ${missing}")
endif()
message(STATUS "all ${n} rules of spec/MODEL.md are named by tests")
