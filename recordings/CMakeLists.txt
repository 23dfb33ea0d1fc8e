# Formats: scenarios, field cases, sessions. The only target that includes nlohmann-json.
add_library(pav_recordings json_read.cpp params_json.cpp scenario.cpp sensor_json.cpp field_case.cpp session.cpp
                           session_io.cpp atomic_file.cpp output_policy.cpp metrics.cpp running_summary.cpp analysis.cpp
                           pilot_script.cpp haptics_json.cpp urban_json.cpp airspace.cpp experiment.cpp json_flat.cpp
                           debrief.cpp lesson.cpp progress.cpp traffic_path.cpp polygon.cpp analysis/mixed_model.cpp analysis/mcnemar.cpp)
target_include_directories(pav_recordings PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_recordings PUBLIC pav_avoidance pav_vehicle pav_input pav_haptics Eigen3::Eigen
                                     PRIVATE nlohmann_json::nlohmann_json pav_warnings)
# Experiment files are validated against their JSON Schema (valijson, header-only). Its json_pointer.hpp trips
# GCC 12's false -Wrestrict (bug 105329), as in the tests.
find_package(valijson REQUIRED)
target_link_libraries(pav_recordings PRIVATE valijson)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(experiment.cpp PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()
add_subdirectory(mcap)
