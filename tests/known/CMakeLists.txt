# Known answers for the analyses of spec/ANALYSIS.md 2.0.0: coverage of the
# reported errors of `frictris fit --sweep` on synthetic sweeps (README.md).
# Debian's python3 with numpy; the main CMakeLists adds this folder.
add_test(NAME analysis/known-answers
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/coverage.py $<TARGET_FILE:frictris>)
# (about 4.5 minutes on 2 idle cores, alone: its 2 processes beside other
# tests would slow the timing-sensitive ones; the timeout allows for a
# loaded machine)
set_tests_properties(analysis/known-answers PROPERTIES LABELS "analysis;python" TIMEOUT 1800
                     RUN_SERIAL TRUE)
