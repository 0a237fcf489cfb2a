# Generates <build>/generated/hysim/version.hpp at every build with the project version and the
# git hash of the source tree (rewritten only when it changes, so nothing rebuilds needlessly).
set(HYSIM_GENERATED_DIR "${PROJECT_BINARY_DIR}/generated")
add_custom_target(hysim_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${HYSIM_GENERATED_DIR}/hysim/version.hpp
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/WriteVersion.cmake
  BYPRODUCTS ${HYSIM_GENERATED_DIR}/hysim/version.hpp
  COMMENT "hysim version header")
