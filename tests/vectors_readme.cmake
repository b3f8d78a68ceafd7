# vectors_readme.cmake - the tables of spec/vectors/README.md, made from the
# vectors themselves, so that they cannot go stale.
#
# cmake -DVECTORS=<spec/vectors> [-DMODE=check|update] -P vectors_readme.cmake
#   check (the default, ctest vectors/readme): fails unless the README's
#   table of trajectories is trajectories.json's (name, what, draw log) and
#   its table of loads cases is loads.json's (name, map, w_c, q, what the
#   case tests), row for row, in order; prints the expected table.
#   update (make vectors): rewrites the two tables in the README.
# Each table stands between the lines `<!-- TABLE: begin ... -->` and
# `<!-- TABLE: end -->` (TABLE: trajectories, loads); the lines in between
# are the table's header and rows.
cmake_minimum_required(VERSION 3.25)
if(NOT MODE)
  set(MODE check)
endif()
set(readme "${VECTORS}/README.md")

# A JSON string as a Markdown table cell (a | would end the cell).
function(cell out text)
  string(REPLACE "|" "\\|" text "${text}")
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

# json and last: the text of VECTORS/file and the last index of its array.
macro(json_array file array)
  file(READ "${VECTORS}/${file}" json)
  string(JSON n LENGTH "${json}" ${array})
  math(EXPR last "${n} - 1")
endmacro()

function(trajectories_table out)
  json_array(trajectories.json trajectories)
  set(t "| trajectory | what it tests | NAME.draws |\n|---|---|---|\n")
  foreach(k RANGE ${last})
    string(JSON name GET "${json}" trajectories ${k} name)
    string(JSON what GET "${json}" trajectories ${k} what)
    string(JSON log GET "${json}" trajectories ${k} draw_log)
    cell(what "${what}")
    if(log)
      set(log yes)
    else()
      set(log "no")
    endif()
    string(APPEND t "| `${name}` | ${what} | ${log} |\n")
  endforeach()
  set(${out} "${t}" PARENT_SCOPE)
endfunction()

function(loads_table out)
  json_array(loads.json cases)
  set(t "| case | map | w_c | q | what it tests |\n|---|---|---|---|---|\n")
  foreach(k RANGE ${last})
    string(JSON name GET "${json}" cases ${k} name)
    string(JSON map GET "${json}" cases ${k} map)
    string(JSON tests GET "${json}" cases ${k} tests)
    # the name is MAP.[tie-]wcW-qQ: W and Q read back to the case's w_c and q
    string(LENGTH "${map}." lm)
    string(SUBSTRING "${name}" 0 ${lm} prefix)
    string(SUBSTRING "${name}" ${lm} -1 tag)
    if(NOT prefix STREQUAL "${map}." OR NOT tag MATCHES "^(tie-)?wc(.+)-q([^-]+)$")
      message(FATAL_ERROR "loads.json: the case ${name} is not named MAP.[tie-]wcW-qQ")
    endif()
    set(wc "${CMAKE_MATCH_2}")
    set(q "${CMAKE_MATCH_3}")
    cell(tests "${tests}")
    string(APPEND t "| `${name}` | `${map}` | ${wc} | ${q} | ${tests} |\n")
  endforeach()
  set(${out} "${t}" PARENT_SCOPE)
endfunction()

# The README's table between the markers of `which`: its text, and where it
# starts and ends (after the begin line, at the end line).
function(readme_table text which out from to)
  string(REGEX MATCH "\n<!-- ${which}: begin[^\n]*-->\n" begin "${text}")
  string(FIND "${text}" "${begin}" b)
  string(FIND "${text}" "\n<!-- ${which}: end -->" e)
  if(begin STREQUAL "" OR b LESS 0 OR e LESS b)
    message(FATAL_ERROR "${readme}: no table `${which}` between <!-- ${which}: begin ... --> "
                        "and <!-- ${which}: end -->")
  endif()
  string(LENGTH "${begin}" lb)
  math(EXPR start "${b} + ${lb}")
  math(EXPR len "${e} + 1 - ${start}")
  string(SUBSTRING "${text}" ${start} ${len} t)
  set(${out} "${t}" PARENT_SCOPE)
  set(${from} ${start} PARENT_SCOPE)
  set(${to} ${e} PARENT_SCOPE)
endfunction()

file(READ "${readme}" text)
trajectories_table(want_trajectories)
loads_table(want_loads)
set(stale "")
foreach(which trajectories loads)
  readme_table("${text}" ${which} have from to)
  if(NOT have STREQUAL want_${which})
    if(MODE STREQUAL "update")
      string(SUBSTRING "${text}" 0 ${from} head)
      math(EXPR after "${to} + 1")
      string(SUBSTRING "${text}" ${after} -1 tail)
      set(text "${head}${want_${which}}${tail}")
    else()
      list(APPEND stale ${which})
      message("spec/vectors/README.md: the table `${which}` should be:\n${want_${which}}")
    endif()
  endif()
endforeach()
if(MODE STREQUAL "update")
  file(WRITE "${readme}" "${text}")
  message(STATUS "the tables of ${readme} are those of the vectors")
elseif(stale)
  message(FATAL_ERROR "spec/vectors/README.md: the table(s) ${stale} are not those of the "
                      "vectors (make vectors rewrites them)")
else()
  message(STATUS "the tables of spec/vectors/README.md are those of the vectors")
endif()
