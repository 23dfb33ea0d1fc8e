# `benchmarks`: the figures the issues name, each against a baseline measured in the same run.
add_executable(benchmarks bench_main.cpp field_bench.cpp sim_bench.cpp stereo_bench.cpp)
target_link_libraries(benchmarks PRIVATE pav_trainer pav_avoidance pav_perception benchmark::benchmark pav_warnings)
target_compile_definitions(benchmarks PRIVATE PAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
