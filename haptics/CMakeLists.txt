# pav_haptics: the haptic cue laws (pure), the UDP stream (packet, sockets, the reference receiver) and the
# device sinks. No SDL in its headers: SDL stays in the .cpp files of the SDL sinks.
find_package(SDL2 2.24 REQUIRED)
# pav_haptics_law: the laws and the cue statistics alone (pure), for what needs them without the devices
# (recordings/: scenario validation, analyze) and so without SDL at link time.
add_library(pav_haptics_law law.cpp stats.cpp)
target_include_directories(pav_haptics_law PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_haptics_law PUBLIC pav_core pav_avoidance Eigen3::Eigen PRIVATE pav_warnings)
add_library(pav_haptics packet.cpp udp.cpp receiver.cpp udp_sink.cpp sdl_rumble.cpp sdl_ff.cpp)
target_include_directories(pav_haptics PUBLIC ${PROJECT_SOURCE_DIR})
# pav_input for the one SDL event pump (its header has no SDL); SDL itself private to the two SDL sinks' .cpp.
target_link_libraries(pav_haptics PUBLIC pav_core pav_haptics_law pav_avoidance pav_input Eigen3::Eigen
                                  PRIVATE SDL2::SDL2 pav_warnings)
