# reference.cmake - reproduces one file of tests/reference/ byte for byte.
#
# cmake -DFRICTRIS=<program> -DREF=<dir> -DOUT=<scratch dir> -DFILE=<name> [-DENGINE=fast] -P reference.cmake
#   NAME.csv              : frictris run NAME.scene, trace compared
#   NAME.map              : frictris run NAME.scene, final map compared
#   NAME.loads-wcW-qQ.txt : frictris loads NAME.map --set w_c=W --set q=Q
# ENGINE (default ref) is passed as --set engine=ENGINE (MODEL.md R14).
if(NOT DEFINED ENGINE)
  set(ENGINE ref)
endif()
file(MAKE_DIRECTORY "${OUT}")
set(actual "${OUT}/${FILE}")
file(REMOVE "${actual}")
if(FILE MATCHES "^(.+)\\.loads-wc([^-]+)-q(.+)\\.txt$")
  set(name "${CMAKE_MATCH_1}")
  execute_process(
    COMMAND "${FRICTRIS}" loads "${REF}/${name}.map" --set "w_c=${CMAKE_MATCH_2}"
            --set "q=${CMAKE_MATCH_3}" --set "engine=${ENGINE}"
    OUTPUT_FILE "${actual}" RESULT_VARIABLE rc)
elseif(FILE MATCHES "^(.+)\\.(csv|map)$")
  set(name "${CMAKE_MATCH_1}")
  if(CMAKE_MATCH_2 STREQUAL "csv")
    set(opt --trace)
  else()
    set(opt --final-map)
  endif()
  execute_process(
    COMMAND "${FRICTRIS}" run "${REF}/${name}.scene" ${opt} "${actual}" --set "engine=${ENGINE}"
    OUTPUT_QUIET RESULT_VARIABLE rc)
else()
  message(FATAL_ERROR "reference.cmake: no rule for ${FILE}")
endif()
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "frictris exited with ${rc} for ${FILE}")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" -E compare_files "${actual}" "${REF}/${FILE}"
                RESULT_VARIABLE diff)
if(NOT diff EQUAL 0)
  execute_process(COMMAND diff "${REF}/${FILE}" "${actual}" OUTPUT_VARIABLE d ERROR_QUIET)
  string(SUBSTRING "${d}" 0 2000 d)
  message(FATAL_ERROR "${FILE} differs from the reference (expected < > actual):\n${d}")
endif()
message(STATUS "${FILE}: identical to the reference (engine = ${ENGINE})")
