# Pilot sources: scripted (cruise, timeline, autopilot, careless, human-operator model, replay) and SDL2
# gamepads/joysticks, and the process's one SDL event pump (sdl_events). SDL's headers and library stay private
# to this target (only joystick.cpp, keyboard_pilot.cpp and sdl_events.cpp include them).
find_package(SDL2 2.24 REQUIRED)
add_library(pav_input keyboard_pilot.cpp flight_mode.cpp cruise_pilot.cpp stick.cpp guidance.cpp timeline_pilot.cpp autopilot.cpp human_operator.cpp
                      replay_pilot.cpp scripted_pilot.cpp joystick.cpp sdl_device.cpp sdl_events.cpp)
target_include_directories(pav_input PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_input PUBLIC pav_core pav_vehicle Eigen3::Eigen PRIVATE SDL2::SDL2 pav_warnings)
