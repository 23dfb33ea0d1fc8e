# pav_formats: the JSON file formats: scenarios (read, validated, --set, written), field cases, pilot scripts
# and stick configurations, study files (validated with valijson against their schema), flattened JSON
# leaves. The only folder whose headers include nlohmann (the readers' helpers in detail/, private to
# recordings/).
add_library(pav_formats scenario_file.cpp field_case.cpp pilot_script.cpp study_file.cpp json_flat.cpp
                        detail/json_read.cpp detail/params_json.cpp detail/sensor_json.cpp detail/urban_json.cpp
                        detail/haptics_json.cpp detail/sagat_json.cpp)
target_include_directories(pav_formats PUBLIC ${PROJECT_SOURCE_DIR})
# nlohmann stays PRIVATE: the targets that include detail/ (pav_record, pav_analysis) link it themselves, and
# nothing else gets its include path.
target_link_libraries(pav_formats PUBLIC pav_scenario pav_input pav_haptics_law
                                  PRIVATE nlohmann_json::nlohmann_json pav_warnings)
# Study files are validated against their JSON Schema (valijson, header-only). Its json_pointer.hpp trips
# GCC 12's false -Wrestrict (bug 105329), as in the tests.
find_package(valijson REQUIRED)
target_link_libraries(pav_formats PRIVATE valijson)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(study_file.cpp detail/sagat_json.cpp PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()
