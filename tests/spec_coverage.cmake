# spec_coverage.cmake - every rule of spec/MODEL.md, and every estimator of
# spec/ANALYSIS.md, is named by a test.
#
# cmake -DSPEC=<spec/MODEL.md | spec/ANALYSIS.md> -DTESTS=<tests dir> -P spec_coverage.cmake
# A rule "## Rn ..." of MODEL.md, or an estimator "- **An ...", "- **D ..."
# or "- **Fn, ..." of ANALYSIS.md, counts as tested when a Check test
# anywhere under tests/ is named after it, START_TEST(Rn_...) or
# START_TEST(Rn<letter>_...) (e.g. R11c_...), which is how the suites name
# their tests.
if(SPEC MATCHES "ANALYSIS\\.md$")
  file(STRINGS "${SPEC}" headings REGEX "^- \\*\\*([AF][0-9]+|D)[ ,]")
  set(id_regex "^- \\*\\*([AF][0-9]+|D)")
  set(least 15)
  set(what "estimators of spec/ANALYSIS.md (A1-A6, D, F1-F8 expected)")
else()
  file(STRINGS "${SPEC}" headings REGEX "^## R[0-9]+ ")
  set(id_regex "^## (R[0-9]+)")
  set(least 15)
  set(what "rules of spec/MODEL.md (R1-R15 expected)")
endif()
file(GLOB_RECURSE sources "${TESTS}/*.c")
set(all "")
foreach(f IN LISTS sources)
  file(READ "${f}" text)
  string(APPEND all "${text}")
endforeach()
set(missing "")
list(LENGTH headings n)
foreach(h IN LISTS headings)
  string(REGEX MATCH "${id_regex}" m "${h}")
  set(id "${CMAKE_MATCH_1}")
  if(NOT all MATCHES "START_TEST\\(${id}[a-z]?_")
    list(APPEND missing "${id}")
  endif()
endforeach()
if(n LESS least)
  message(FATAL_ERROR "only ${n} ${what}")
endif()
if(missing)
  message(FATAL_ERROR "with no test naming them: ${missing}")
endif()
message(STATUS "all ${n} ${what} are named by tests")
