# The libraries, one per layer, with one-way dependencies (README, "Layout"):
#
#   common   <- model <- exact (GMP)
#                      <- io <- analysis (GSL)
#                            <- conformance
#            <- model <- render (libpng)
#   the program (cli/) on top of the public headers only.
#
# common is an object library folded into libfrictris_model, so that a
# consumer of the model links one library and libm.  Every library is built
# with hidden visibility: only what the installed headers declare
# (FT_EXPORT) is exported from a shared library.

set(FRICTRIS_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include)
# libm, by name (-lm), where the C library keeps it apart
find_library(FRICTRIS_LIBM m)
set(FRICTRIS_GENERATED ${PROJECT_BINARY_DIR}/include)
configure_file(include/frictris/version.h.in ${FRICTRIS_GENERATED}/frictris/version.h @ONLY)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

# frictris_layer(NAME SOURCES...): the library frictris_NAME, exported as
# frictris::NAME, with the public headers on its interface and the private
# headers of src/ for its own sources only.
function(frictris_layer name)
  add_library(frictris_${name} ${ARGN})
  add_library(frictris::${name} ALIAS frictris_${name})
  frictris_target(frictris_${name})
  target_include_directories(frictris_${name}
    PUBLIC $<BUILD_INTERFACE:${FRICTRIS_INCLUDE}> $<BUILD_INTERFACE:${FRICTRIS_GENERATED}>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(frictris_${name} PRIVATE FT_BUILDING_LIBRARY)
  set_target_properties(frictris_${name} PROPERTIES
    C_VISIBILITY_PRESET hidden
    VERSION ${PROJECT_VERSION}
    SOVERSION ${FRICTRIS_SOVERSION}
    EXPORT_NAME ${name})
  if(FRICTRIS_LIBM)
    target_link_libraries(frictris_${name} PRIVATE m) # every layer computes
  endif()
endfunction()

# ------------------------------------------------ common (libc only)
add_library(frictris_common OBJECT
  common/error.c common/buffer.c common/version.c common/text.c common/csv.c common/assert.c
  common/number.c common/format.c)
frictris_target(frictris_common)
target_include_directories(frictris_common PRIVATE
  ${FRICTRIS_INCLUDE} ${FRICTRIS_GENERATED} ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(frictris_common PRIVATE FT_BUILDING_LIBRARY)
set_target_properties(frictris_common PROPERTIES
  C_VISIBILITY_PRESET hidden POSITION_INDEPENDENT_CODE ${BUILD_SHARED_LIBS})

# ------------------------------------- model (R1-R15: libc, libm only)
frictris_layer(model
  model/lattice.c model/rng.c model/params.c model/rules.c model/deposit.c model/loads.c
  model/precision.c model/sim.c model/engine_ref.c model/engine_fast.c model/fast_loads.c
  $<TARGET_OBJECTS:frictris_common>)
if(FRICTRIS_FUZZ)
  # The model's loops compare numbers, not input bytes: tracing every
  # comparison (libFuzzer's trace-cmp) was half the time of fuzz_loads and
  # fuzz_dynamics and guides nothing (their inputs are read by
  # fuzz_data_producer, whose comparisons stay traced).  Edge coverage stays.
  target_compile_options(frictris_model PRIVATE -fno-sanitize-coverage=trace-cmp)
endif()

# ------------------------------------- exact (R15's exact arithmetic: GMP)
set(FRICTRIS_LIBRARIES model)
if(FRICTRIS_EXACT)
  find_package(GMP REQUIRED)
  frictris_layer(exact exact/exact.c)
  target_link_libraries(frictris_exact PUBLIC frictris_model PRIVATE GMP::GMP)
  list(APPEND FRICTRIS_LIBRARIES exact)
endif()

# ------------------------------------------- io (the formats of FORMATS.md)
frictris_layer(io
  io/scene.c io/map.c io/trace.c io/loads_dump.c io/drawlog.c io/sweep_file.c
  io/sweep_index.c io/csv.c io/path.c io/manifest.c io/checkpoint.c io/print.c)
target_link_libraries(frictris_io PUBLIC frictris_model)
list(APPEND FRICTRIS_LIBRARIES io)

# --------------------------------------- analysis (ANALYSIS.md: GSL)
if(FRICTRIS_ANALYSIS)
  find_package(GSL REQUIRED)
  frictris_layer(analysis analysis/bootstrap.c analysis/fit.c analysis/mobility.c analysis/plan.c
                 analysis/point.c analysis/sweep_analysis.c analysis/sweep_stats.c
                 analysis/sweep_tables.c)
  target_link_libraries(frictris_analysis PUBLIC frictris_io PRIVATE GSL::gsl)
  list(APPEND FRICTRIS_LIBRARIES analysis)
endif()

# ---------------------------------------------- render (pictures: libpng)
if(FRICTRIS_RENDER)
  find_package(PNG REQUIRED)
  frictris_layer(render render/render.c)
  target_link_libraries(frictris_render PUBLIC frictris_model PRIVATE PNG::PNG)
  list(APPEND FRICTRIS_LIBRARIES render)
endif()

# --------------------------------- conformance (test vectors, verify)
frictris_layer(conformance conformance/vectors.c conformance/verify.c conformance/conform.c)
target_link_libraries(frictris_conformance PUBLIC frictris_io)
list(APPEND FRICTRIS_LIBRARIES conformance)

# ---------------------------------------------------------- the program
if(FRICTRIS_PROGRAM)
  add_subdirectory(cli)
endif()

# ------------------------------------------------------------- install
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/install.cmake)
