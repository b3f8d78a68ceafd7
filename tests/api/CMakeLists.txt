# A project that uses an installed frictris through CMake (tests/install.sh):
# the consumer asks for the model component only, so that none of GSL, GMP
# and libpng is needed to configure or link it; the API suite asks for
# every component.
cmake_minimum_required(VERSION 3.16)
project(frictris_consumer C)
set(CMAKE_C_STANDARD 11)

find_package(frictris 1.2 REQUIRED COMPONENTS model)
add_executable(consumer consumer.c)
target_link_libraries(consumer PRIVATE frictris::model)

if(FRICTRIS_API_SUITE)
  find_package(frictris 1.2 REQUIRED) # every component
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CHECK REQUIRED IMPORTED_TARGET check)
  add_executable(test_api test_api.c)
  target_compile_options(test_api PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wshadow
                         -Wstrict-prototypes -Werror)
  target_link_libraries(test_api PRIVATE frictris::model frictris::exact frictris::io
                        frictris::analysis frictris::render frictris::conformance
                        PkgConfig::CHECK)
endif()
