# pav_session: sensors, plants, the one session runner and its components, experiments, replay, pilots,
# pacing, the recorded session (journal, signals, stamping) as a library call, and where the data is
# (assets.hpp: $PAVTRAINER_DATA, the install's share/pavtrainer, this source tree's assets/).

# The commit of the binary that runs, not of the last configure: cmake/pav_version.cmake runs at every build
# and rewrites version.cpp only when the commit (or its -dirty mark) changed, so nothing else rebuilds.
# Not under generated/: an older build folder has a generated/trainer/session/version.hpp that would shadow the
# header.
find_package(Git QUIET)
set(PAV_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/version/version.cpp)
add_custom_target(pav_version_stamp
                  COMMAND ${CMAKE_COMMAND} -DGIT=${GIT_EXECUTABLE} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                          -DVERSION=${PROJECT_VERSION} -DOUTPUT=${PAV_VERSION_CPP}
                          -P ${PROJECT_SOURCE_DIR}/cmake/pav_version.cmake
                  BYPRODUCTS ${PAV_VERSION_CPP} VERBATIM)

add_library(pav_session sensor.cpp camera_sensor.cpp plant.cpp runner.cpp experiment.cpp replay.cpp pilots.cpp
                        pacer.cpp recorded.cpp assets.cpp haptics.cpp
                        airspace_monitor.cpp lesson.cpp ${PAV_VERSION_CPP})
add_dependencies(pav_session pav_version_stamp)
target_include_directories(pav_session PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_session PUBLIC pav_render pav_world pav_analysis pav_formats pav_record pav_avoidance pav_perception pav_vehicle
                                         pav_input pav_haptics PRIVATE pav_warnings)
# The install layout relative to bin/, and this source tree, for the data lookup only.
file(RELATIVE_PATH PAV_INSTALL_DATA_REL "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${PAV_INSTALL_DATADIR}")
set_source_files_properties(assets.cpp PROPERTIES COMPILE_DEFINITIONS
                            "PAV_INSTALL_DATA_REL=\"${PAV_INSTALL_DATA_REL}\";PAV_SOURCE_ASSETS=\"${PROJECT_SOURCE_DIR}/assets\"")
