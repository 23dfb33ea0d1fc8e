# Pilot sources. For now the scripted cruise pilot; SDL2 and timelines come with their issue.
add_library(pav_input cruise_pilot.cpp replay_pilot.cpp)
target_include_directories(pav_input PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_input PUBLIC pav_vehicle Eigen3::Eigen PRIVATE pav_warnings)
