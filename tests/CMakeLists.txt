find_package(Catch2 2 REQUIRED)
include(Catch)

# Catch2's main is compiled once and shared by the per-folder test executables.
add_library(pav_catch_main OBJECT main.cpp)
target_link_libraries(pav_catch_main PUBLIC Catch2::Catch2)

# One executable per source folder, mirroring the tree; CTest sees every TEST_CASE.
function(pav_add_tests name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE pav_catch_main ${ARG_LIBS} pav_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE PAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

pav_add_tests(test_avoidance SOURCES avoidance/field_test.cpp avoidance/converter_test.cpp
                                     avoidance/potential_grid_test.cpp LIBS pav_avoidance)
pav_add_tests(test_vehicle SOURCES vehicle/vehicle_test.cpp vehicle/command_test.cpp LIBS pav_vehicle)
find_package(valijson REQUIRED)
pav_add_tests(test_recordings
              SOURCES recordings/scenario_test.cpp recordings/session_test.cpp recordings/session_io_test.cpp
                      recordings/metrics_test.cpp recordings/schema_test.cpp recordings/pilot_script_test.cpp
                      recordings/frame_fields_test.cpp
              LIBS pav_recordings pav_session nlohmann_json::nlohmann_json valijson)
pav_add_tests(test_perception SOURCES avoidance/perception_test.cpp LIBS pav_perception pav_render)
pav_add_tests(test_trainer SOURCES trainer/render/render_test.cpp trainer/session/runner_test.cpp
                                   trainer/session/replay_test.cpp trainer/session/pilots_test.cpp
                                   trainer/session/pacer_test.cpp trainer/session/camera_sensor_test.cpp
                                   trainer/session/recorded_test.cpp trainer/cli/cli_test.cpp
                                   trainer/render/flight_plot_test.cpp trainer/render/scene_test.cpp
                                   trainer/world/world_test.cpp trainer/session/sensor_test.cpp
              LIBS pav_session nlohmann_json::nlohmann_json PNG::PNG valijson)
target_compile_definitions(test_trainer PRIVATE PAV_TRAINER_EXE="$<TARGET_FILE:pavtrainer>")
add_dependencies(test_trainer pavtrainer)
# The bad-input corpus alone: it needs only the executable, so it builds in seconds.
pav_add_tests(test_cli SOURCES trainer/cli/bad_input_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE PAV_TRAINER_EXE="$<TARGET_FILE:pavtrainer>")
add_dependencies(test_cli pavtrainer)
find_package(SDL2 2.24 REQUIRED)
pav_add_tests(test_input SOURCES input/stick_test.cpp input/timeline_pilot_test.cpp input/autopilot_test.cpp
                                 input/human_operator_test.cpp input/replay_pilot_test.cpp input/joystick_test.cpp
              LIBS pav_input pav_session SDL2::SDL2)
# valijson's json_pointer.hpp inlines std::string::replace, which trips GCC 12's false -Wrestrict
# (GCC bug 105329); only the files that include it are exempted.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(recordings/schema_test.cpp recordings/frame_fields_test.cpp trainer/session/runner_test.cpp
                              PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()
