# Fuzz targets, one file each (fuzz_TARGET.c, LLVMFuzzerTestOneInput).
#
# Every build makes replay_TARGET (replay.c's main(), any compiler), and
# ctest (label fuzz) replays fuzz/corpus/TARGET and fuzz/regressions/TARGET
# with it.  With -DFRICTRIS_FUZZ=ON (clang) it also makes the libFuzzer
# binaries fuzz_TARGET, with ASan + UBSan; `make fuzz` runs a campaign.
set(FRICTRIS_FUZZ_TARGETS scene map loads dynamics checkpoint)

add_library(frictris_fuzzsupport STATIC fuzz_data_producer.c)
frictris_target(frictris_fuzzsupport)
target_link_libraries(frictris_fuzzsupport PUBLIC frictris_model frictris_io)

foreach(t IN LISTS FRICTRIS_FUZZ_TARGETS)
  add_executable(replay_${t} fuzz_${t}.c replay.c)
  frictris_target(replay_${t})
  target_link_libraries(replay_${t} PRIVATE frictris_fuzzsupport)
  if(FRICTRIS_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.c)
    frictris_target(fuzz_${t})
    target_link_libraries(fuzz_${t} PRIVATE frictris_fuzzsupport)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endif()
  if(FRICTRIS_TESTS)
    add_test(NAME fuzz/${t}
      COMMAND replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}
              ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
    set_tests_properties(fuzz/${t} PROPERTIES LABELS "fuzz" TIMEOUT 600)
  endif()
endforeach()
