# pav_haptics: the haptic cue laws (pure), the UDP stream (packet, sockets, the reference receiver) and the
# device sinks. No SDL in its headers: SDL stays in the .cpp files of the SDL sinks.
add_library(pav_haptics law.cpp packet.cpp udp.cpp receiver.cpp stats.cpp udp_sink.cpp)
target_include_directories(pav_haptics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_haptics PUBLIC pav_avoidance Eigen3::Eigen PRIVATE pav_warnings)
