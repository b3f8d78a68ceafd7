# The second implementation of spec/ANALYSIS.md (README.md in this folder):
# `frictris fit --sweep --bootstrap` against analysis2.py, written from the
# spec alone, on a simulated sweep set and a synthetic one.  Needs
# /usr/bin/python3 with numpy and scipy.
add_test(NAME analysis/second-implementation
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:frictris>)
set_tests_properties(analysis/second-implementation PROPERTIES
                     LABELS "analysis;python" TIMEOUT 300)
