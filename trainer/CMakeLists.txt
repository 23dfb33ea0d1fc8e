configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/trainer/version.hpp @ONLY)

# OSMesa (software GL, no display) only inside render*.cpp.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
add_library(pav_trainer world.cpp sensor.cpp session_loop.cpp replay.cpp heatmap.cpp pilots.cpp pacer.cpp render.cpp
                        camera_sensor.cpp experiment.cpp flight_plot.cpp)
target_include_directories(pav_trainer PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(pav_trainer PUBLIC pav_recordings pav_avoidance pav_perception pav_vehicle pav_input
                                  PRIVATE PNG::PNG PkgConfig::OSMESA pav_warnings)

add_executable(pavtrainer main.cpp)
target_link_libraries(pavtrainer PRIVATE pav_trainer CLI11::CLI11 pav_warnings)
# The gamepad mapping database shipped with the source (skipped if absent; --mappings adds more).
target_compile_definitions(pavtrainer PRIVATE PAV_MAPPING_DB="${PROJECT_SOURCE_DIR}/assets/input/gamecontrollerdb.txt")
