# pav_scenario: what a session is flown in, as plain types: the scenario, the city, the airspace and its
# geometry, polygons, traffic paths, ConfigError. No nlohmann, no file I/O, no session frames.
# The parameter structs of input/ and haptics/ are used as header types only (no calls), so no link to their
# targets: the world (pav_world) stays free of SDL.
add_library(pav_scenario scenario.cpp polygon.cpp traffic_path.cpp airspace_geometry.cpp)
target_include_directories(pav_scenario PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_scenario PUBLIC pav_avoidance pav_vehicle Eigen3::Eigen PRIVATE pav_warnings)
