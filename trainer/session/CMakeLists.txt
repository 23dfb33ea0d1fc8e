# pav_session: sensors, plants, the one session runner and its components, experiments, replay, pilots,
# pacing, and the recorded session (journal, signals, stamping) as a library call.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/trainer/session/version.hpp @ONLY)
add_library(pav_session sensor.cpp camera_sensor.cpp plant.cpp runner.cpp experiment.cpp replay.cpp pilots.cpp
                        pacer.cpp recorded.cpp)
target_include_directories(pav_session PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(pav_session PUBLIC pav_render pav_world pav_recordings pav_avoidance pav_perception pav_vehicle
                                         pav_input PRIVATE pav_warnings)
