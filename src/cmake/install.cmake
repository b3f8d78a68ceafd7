# install.cmake - cmake --install: the libraries (one export set per
# library, namespaced frictris::NAME), the public headers and the generated
# version header, a frictrisConfig.cmake with components and its version
# file, a pkg-config file per library, the test vectors, the program.
include(CMakePackageConfigHelpers)
set(FRICTRIS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/frictris)

foreach(lib IN LISTS FRICTRIS_LIBRARIES)
  install(TARGETS frictris_${lib} EXPORT frictris-${lib}-targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT frictris-${lib}-targets NAMESPACE frictris:: DESTINATION ${FRICTRIS_CMAKE_DIR})
endforeach()

install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/frictris
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${FRICTRIS_GENERATED}/frictris/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/frictris)

configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/frictrisConfig.cmake.in
  ${PROJECT_BINARY_DIR}/frictrisConfig.cmake INSTALL_DESTINATION ${FRICTRIS_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/frictrisConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/frictrisConfig.cmake
        ${PROJECT_BINARY_DIR}/frictrisConfigVersion.cmake
        ${CMAKE_CURRENT_SOURCE_DIR}/cmake/FindGMP.cmake
        DESTINATION ${FRICTRIS_CMAKE_DIR})

# frictris_pc(LIB REQUIRES REQUIRES_PRIVATE LIBS_PRIVATE DESCRIPTION):
# frictris-LIB.pc.  Static builds: `pkg-config --static` adds the private
# parts.  The prefix is relative to the .pc file's folder, so that an
# installed tree can move (cmake --install --prefix, make install PREFIX=).
file(RELATIVE_PATH PC_PREFIX_FROM_PCDIR /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
string(REGEX REPLACE "/$" "" PC_PREFIX_FROM_PCDIR "${PC_PREFIX_FROM_PCDIR}")
function(frictris_pc lib requires requires_private libs_private description)
  if(NOT lib IN_LIST FRICTRIS_LIBRARIES)
    return() # left out of this build
  endif()
  set(PC_NAME frictris-${lib})
  set(PC_LIB frictris_${lib})
  set(PC_REQUIRES ${requires})
  set(PC_REQUIRES_PRIVATE ${requires_private})
  set(PC_LIBS_PRIVATE ${libs_private})
  set(PC_DESCRIPTION ${description})
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/frictris.pc.in
                 ${PROJECT_BINARY_DIR}/pkgconfig/frictris-${lib}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/pkgconfig/frictris-${lib}.pc
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endfunction()
frictris_pc(model "" "" "-lm" "the friction Tetris model (spec/MODEL.md R1-R15)")
frictris_pc(exact "frictris-model" "gmp" "" "the exact arithmetic of R15 (GMP)")
frictris_pc(io "frictris-model" "" "" "the file formats of spec/FORMATS.md")
frictris_pc(analysis "frictris-io" "gsl" "" "the paper's analyses, spec/ANALYSIS.md (GSL)")
frictris_pc(render "frictris-model" "libpng" "" "pictures of configurations (libpng)")
frictris_pc(conformance "frictris-io" "" "" "the test vectors and their checker")

install(DIRECTORY ${PROJECT_SOURCE_DIR}/spec/vectors/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/frictris/vectors)
