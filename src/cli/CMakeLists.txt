# The frictris program: argv, exit statuses, signals, processes and gnuplot,
# over the libraries' public headers only (no include path to their private
# headers).  frictris_cli holds the commands, so that tests can run the
# program in their own process (tests/cli/test_cli.c).

# The gnuplot templates of frictris paper, embedded (embed.cmake).
set(paper_templates head fig2-panels fig3-rho-t fig4-rho-inf fig5-wcstar fig6-collapse fig7-janssen
    fig8-mobility fig9-beta fig10-beta-study)
list(TRANSFORM paper_templates PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/paper/)
list(TRANSFORM paper_templates APPEND .gp)
string(REPLACE ";" "|" paper_templates_arg "${paper_templates}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/paper_templates.c
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/paper_templates.c
          -DTEMPLATES=${paper_templates_arg} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${paper_templates} ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  COMMENT "Embedding the gnuplot templates of frictris paper" VERBATIM)

# The accuracy measurements of frictris plan, embedded (embed_accuracy.cmake).
set(plan_csv_name spec/reports/bench/accuracy-2026-12-24.csv)
set(plan_csv ${PROJECT_SOURCE_DIR}/${plan_csv_name})
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/plan_data.c
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/plan_data.c -DCSV=${plan_csv}
          -DNAME=${plan_csv_name} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_accuracy.cmake
  DEPENDS ${plan_csv} ${CMAKE_CURRENT_SOURCE_DIR}/embed_accuracy.cmake
  COMMENT "Embedding the accuracy measurements of frictris plan" VERBATIM)

add_library(frictris_cli STATIC
  cli.c message.c files.c options.c scene_load.c exact_guard.c
  cmd_run.c checkpoint.c cmd_map.c cmd_render.c cmd_verify.c
  cmd_conform.c conform_case.c conform_junit.c spawn.c
  sweepdir.c lock.c cmd_sweep.c sweep_slurm.c cmd_merge.c cmd_fit.c
  cmd_paper.c paper_figures.c paper_report.c gnuplot.c cmd_plan.c
  ${CMAKE_CURRENT_BINARY_DIR}/paper_templates.c ${CMAKE_CURRENT_BINARY_DIR}/plan_data.c)
frictris_target(frictris_cli)
target_include_directories(frictris_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(frictris_cli PUBLIC frictris_model frictris_exact frictris_io
                      frictris_analysis frictris_render frictris_conformance)
if(FRICTRIS_LIBM)
  target_link_libraries(frictris_cli PUBLIC m)
endif()
# Where `frictris verify` finds the vectors, from the folder of the program:
# the installed layout (bin/ beside share/), which the build tree mirrors.
file(RELATIVE_PATH vectors_from_bindir /prefix/${CMAKE_INSTALL_BINDIR}
     /prefix/${CMAKE_INSTALL_DATADIR}/frictris/vectors)
target_compile_definitions(frictris_cli PRIVATE FT_VECTORS_FROM_BINDIR="${vectors_from_bindir}")

add_executable(frictris main.c)
frictris_target(frictris)
target_link_libraries(frictris PRIVATE frictris_cli)
set_target_properties(frictris PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_BINDIR})
# The build tree as the installed one: BINDIR/frictris and
# DATADIR/frictris/vectors (a link to spec/vectors), and build/frictris,
# the path the README and the scripts use.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/frictris)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/spec/vectors
     ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/frictris/vectors SYMBOLIC)
add_custom_command(TARGET frictris POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E create_symlink ${CMAKE_INSTALL_BINDIR}/frictris
          ${PROJECT_BINARY_DIR}/frictris
  VERBATIM)
# A shared build's installed program finds its libraries beside it,
# wherever the prefix is ($ORIGIN/../lib).
file(RELATIVE_PATH libdir_from_bindir /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${CMAKE_INSTALL_LIBDIR})
set_target_properties(frictris PROPERTIES INSTALL_RPATH "$ORIGIN/${libdir_from_bindir}")
install(TARGETS frictris RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
