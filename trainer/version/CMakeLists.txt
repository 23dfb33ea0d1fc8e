# pav_version: the version and commit of the binary (version.hpp), its own tiny target so that what only
# prints them (the report's footer) needs nothing else of the trainer.

# The commit of the binary that runs, not of the last configure: cmake/pav_version.cmake runs at every build
# and rewrites version.cpp only when the commit (or its -dirty mark) changed, so nothing else rebuilds.
# Not under generated/: an older build folder has a generated/trainer/session/version.hpp that would shadow the
# header.
find_package(Git QUIET)
set(PAV_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_custom_target(pav_version_stamp
                  COMMAND ${CMAKE_COMMAND} -DGIT=${GIT_EXECUTABLE} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                          -DVERSION=${PROJECT_VERSION} -DOUTPUT=${PAV_VERSION_CPP}
                          -P ${PROJECT_SOURCE_DIR}/cmake/pav_version.cmake
                  BYPRODUCTS ${PAV_VERSION_CPP} VERBATIM)
add_library(pav_version STATIC ${PAV_VERSION_CPP})
add_dependencies(pav_version pav_version_stamp)
target_include_directories(pav_version PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_version PRIVATE pav_warnings)
