# pav_session: sensors, plants, the one session runner and its components (the scenario's: assist, wind,
# airspace), the optical-axes run (Section VI), replay, pilots,
# pacing, the recorded session (journal, signals, stamping) as a library call, and where the data is
# (assets.hpp: $PAVTRAINER_DATA, the install's share/pavtrainer, this source tree's assets/).

add_library(pav_session sensor.cpp camera_sensor.cpp plant.cpp runner.cpp scenario_components.cpp assist.cpp
                        optical_axes.cpp replay.cpp pilots.cpp pacer.cpp recorded.cpp assets.cpp haptic_cue.cpp
                        airspace_monitor.cpp lesson.cpp sagat_probes.cpp)
target_include_directories(pav_session PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_session PUBLIC pav_core pav_render pav_world pav_analysis pav_formats pav_record pav_avoidance pav_perception pav_vehicle
                                         pav_input pav_haptics pav_version PRIVATE pav_warnings)
# The install layout relative to bin/, and this source tree, for the data lookup only.
file(RELATIVE_PATH PAV_INSTALL_DATA_REL "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${PAV_INSTALL_DATADIR}")
set_source_files_properties(assets.cpp PROPERTIES COMPILE_DEFINITIONS
                            "PAV_INSTALL_DATA_REL=\"${PAV_INSTALL_DATA_REL}\";PAV_SOURCE_ASSETS=\"${PROJECT_SOURCE_DIR}/assets\"")
