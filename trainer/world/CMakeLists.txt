# pav_world: the compiled world of a scenario (obstacle geometry, motion, sampled points, clearance).
add_library(pav_world world.cpp city.cpp wind.cpp traffic.cpp traffic_index.cpp)
target_include_directories(pav_world PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_world PUBLIC pav_core pav_scenario pav_vehicle Eigen3::Eigen PRIVATE pav_warnings)
