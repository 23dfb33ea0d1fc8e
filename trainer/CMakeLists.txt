# OSMesa (software GL, no display) only inside render*.cpp.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
add_library(pav_trainer world.cpp sensor.cpp session_loop.cpp replay.cpp heatmap.cpp pilots.cpp pacer.cpp render.cpp
                        camera_sensor.cpp experiment.cpp)
target_include_directories(pav_trainer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_trainer PUBLIC pav_recordings pav_avoidance pav_perception pav_vehicle pav_input pav_assets
                                  PRIVATE PNG::PNG PkgConfig::OSMESA pav_warnings)

# pav_assets: where the data is ($PAVTRAINER_DATA, the install's share/pavtrainer, this source tree's assets/).
file(RELATIVE_PATH PAV_INSTALL_DATA_REL "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${PAV_INSTALL_DATADIR}")
add_library(pav_assets assets.cpp)
target_include_directories(pav_assets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_assets PRIVATE pav_warnings)
target_compile_definitions(pav_assets PRIVATE PAV_INSTALL_DATA_REL="${PAV_INSTALL_DATA_REL}"
                                              PAV_SOURCE_ASSETS="${PROJECT_SOURCE_DIR}/assets")

# pav_version: the version and commit of the binary, rewritten at every build when the commit changes.
find_package(Git QUIET)
# Not in generated/: an older build folder has a generated/trainer/version.hpp that would shadow the header.
set(PAV_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/version/version.cpp)
add_custom_target(pav_version_stamp
                  COMMAND ${CMAKE_COMMAND} -DGIT=${GIT_EXECUTABLE} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                          -DVERSION=${PROJECT_VERSION} -DOUTPUT=${PAV_VERSION_CPP}
                          -P ${PROJECT_SOURCE_DIR}/cmake/pav_version.cmake
                  BYPRODUCTS ${PAV_VERSION_CPP} VERBATIM)
add_library(pav_version ${PAV_VERSION_CPP})
add_dependencies(pav_version pav_version_stamp)
target_include_directories(pav_version PUBLIC ${PROJECT_SOURCE_DIR})

add_executable(pavtrainer main.cpp)
target_link_libraries(pavtrainer PRIVATE pav_trainer pav_version CLI11::CLI11 pav_warnings)
