# A project that embeds frictris's sources (add_subdirectory) and uses the
# model only (tests/install.sh): with the layers that need GMP, GSL and
# libpng left out, it configures and builds without any of them.
cmake_minimum_required(VERSION 3.25)
project(frictris_embed C)
set(CMAKE_C_STANDARD 11)

set(FRICTRIS_EXACT OFF CACHE BOOL "")
set(FRICTRIS_ANALYSIS OFF CACHE BOOL "")
set(FRICTRIS_RENDER OFF CACHE BOOL "")
add_subdirectory(${FRICTRIS_SOURCE} frictris)

add_executable(consumer ${CMAKE_CURRENT_SOURCE_DIR}/../consumer.c)
target_link_libraries(consumer PRIVATE frictris::model)
