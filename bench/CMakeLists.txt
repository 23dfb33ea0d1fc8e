# `benchmarks`: the figures the issues name, each against a baseline measured in the same run.
add_executable(benchmarks bench_main.cpp field_bench.cpp sim_bench.cpp recording_bench.cpp stereo_bench.cpp
                          haptics_bench.cpp safety_bench.cpp
                          airways_bench.cpp)
# nlohmann-json only for the recording benchmark's baseline (the plain DOM path).
target_link_libraries(benchmarks PRIVATE pav_session pav_haptics pav_safety pav_avoidance pav_perception benchmark::benchmark
                                         nlohmann_json::nlohmann_json pav_warnings)
target_compile_definitions(benchmarks PRIVATE PAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# `session_memory`: peak memory and write time of a one-hour recorded session, before (frames held) vs after
# (streamed), each in a child process (scripts/bench.sh runs it first).
add_executable(session_memory session_memory.cpp)
target_link_libraries(session_memory PRIVATE pav_session pav_warnings)
target_compile_definitions(session_memory PRIVATE PAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# `view_bench`: the live view's frame time with the HUD vs the scene alone and the camera render;
# the debrief video's output frames per second. Needs a display: run under xvfb-run (scripts/bench.sh).
add_executable(view_bench view_bench.cpp)
find_package(SDL2 2.24 REQUIRED)
target_link_libraries(view_bench PRIVATE pav_view pav_session SDL2::SDL2 pav_warnings)
target_compile_definitions(view_bench PRIVATE PAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
