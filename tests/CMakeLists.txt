find_package(Catch2 2 REQUIRED)
include(Catch)

# Catch2's main is compiled once and shared by the per-folder test executables.
add_library(pav_catch_main OBJECT main.cpp)
target_link_libraries(pav_catch_main PUBLIC Catch2::Catch2)

# One executable per source folder, mirroring the tree; CTest sees every TEST_CASE. Catch2 tags become CTest
# labels (`ctest -L unit`, `ctest -L functional`): Debian's Catch2 v2 cannot label by tag, so each executable is
# discovered once per tag it has (TAGS, default both; a discovery that finds nothing warns at every build), each
# discovery listing only its tag's cases. A case with neither tag or both, or a tag its executable does not
# declare, would be lost or run twice: "catch tags" below fails on it.
set(PAV_TEST_EXECUTABLES "")
function(pav_add_tests name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;TAGS" ${ARGN})
  if(NOT ARG_TAGS)
    set(ARG_TAGS unit functional)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE pav_catch_main ${ARG_LIBS} pav_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE PAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  foreach(tag IN LISTS ARG_TAGS)
    catch_discover_tests(${name} TEST_SPEC "[${tag}]" WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                         PROPERTIES LABELS ${tag})
  endforeach()
  # '|' between executables and ',' between tags keep the list one argument of the check below.
  list(JOIN ARG_TAGS "," tags)
  set(PAV_TEST_EXECUTABLES "${PAV_TEST_EXECUTABLES}|$<TARGET_FILE:${name}>=${tags}" PARENT_SCOPE)
endfunction()

pav_add_tests(test_core SOURCES core/check_test.cpp core/names_test.cpp core/units_test.cpp core/random_test.cpp
                                core/param_info_test.cpp core/text_test.cpp
              LIBS pav_core TAGS unit)
pav_add_tests(test_avoidance SOURCES avoidance/field_test.cpp avoidance/converter_test.cpp
                                     avoidance/potential_grid_test.cpp avoidance/improved_test.cpp
                                     avoidance/qp3_test.cpp avoidance/filter_test.cpp
              LIBS pav_avoidance TAGS unit)
# The layering of the tree (docs/architecture.md): each folder's forbidden includes, read from the sources.
pav_add_tests(test_structure SOURCES structure/include_rules_test.cpp TAGS unit)
find_package(SDL2 2.24 REQUIRED)
pav_add_tests(test_haptics SOURCES haptics/law_test.cpp haptics/packet_test.cpp haptics/sdl_sinks_test.cpp
                                   haptics/receiver_test.cpp
              LIBS pav_haptics pav_session SDL2::SDL2)
target_compile_definitions(test_haptics PRIVATE PAV_TRAINER_EXE="$<TARGET_FILE:pavtrainer>")
add_dependencies(test_haptics pavtrainer)
pav_add_tests(test_vehicle SOURCES vehicle/vehicle_test.cpp vehicle/command_test.cpp LIBS pav_vehicle)
find_package(valijson REQUIRED)
pav_add_tests(test_recordings
              SOURCES recordings/analysis/airspace_metrics_test.cpp recordings/analysis/analysis_test.cpp
                      recordings/analysis/mcnemar_test.cpp recordings/analysis/metrics_test.cpp
                      recordings/analysis/mixed_model_test.cpp recordings/analysis/running_summary_test.cpp
                      recordings/analysis/session_analysis_test.cpp recordings/analysis/tables_test.cpp
                      recordings/json/pilot_script_test.cpp recordings/json/scenario_file_test.cpp
                      recordings/json/schema_test.cpp recordings/json/urban_test.cpp
                      recordings/scenario/config_error_test.cpp recordings/scenario/traffic_path_test.cpp
                      recordings/session/compressed_file_test.cpp recordings/session/frame_fields_test.cpp
                      recordings/session/session_io_test.cpp recordings/session/session_stream_test.cpp
                      recordings/session/session_test.cpp recordings/session/tlx_test.cpp
                      recordings/session/sagat_test.cpp recordings/analysis/tlx_model_test.cpp
                      recordings/analysis/sagat_model_test.cpp recordings/json/sagat_json_test.cpp
              LIBS pav_scenario pav_formats pav_record pav_analysis pav_session nlohmann_json::nlohmann_json valijson)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")  # std::string + chains: GCC 12's false -Wrestrict (bug 105329)
  set_source_files_properties(recordings/analysis/analysis_test.cpp recordings/analysis/mixed_model_test.cpp
                              PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()
pav_add_tests(test_perception SOURCES avoidance/perception_test.cpp LIBS pav_perception pav_render)
pav_add_tests(test_trainer SOURCES trainer/render/gl/render_test.cpp trainer/session/runner_test.cpp
                                   trainer/session/replay_test.cpp trainer/session/pilots_test.cpp
                                   trainer/session/pacer_test.cpp trainer/session/camera_sensor_test.cpp
                                   trainer/session/recorded_test.cpp trainer/session/assets_test.cpp
                                   trainer/cli/cli_test.cpp trainer/render/charts/flight_plot_test.cpp
                                   trainer/render/charts/line_plot_test.cpp
                                   trainer/render/gl/scene_test.cpp trainer/world/world_test.cpp
                                   trainer/session/sensor_test.cpp trainer/session/haptic_cue_test.cpp
                                   trainer/session/sensor_test.cpp trainer/world/city_test.cpp trainer/world/wind_test.cpp
                                   trainer/session/airspace_monitor_test.cpp trainer/cli/scenarios_test.cpp
                                   trainer/session/scenario_components_test.cpp
                                   trainer/session/sagat_probes_test.cpp
              LIBS pav_session nlohmann_json::nlohmann_json PNG::PNG valijson)
target_compile_definitions(test_trainer PRIVATE PAV_TRAINER_EXE="$<TARGET_FILE:pavtrainer>")
add_dependencies(test_trainer pavtrainer)
# The safety suite: its generator, statistics, replay of its flights, the --jobs merge, the two mechanisms.
pav_add_tests(test_safety SOURCES trainer/safety/safety_test.cpp trainer/safety/mechanisms_test.cpp
                                  trainer/safety/filter_property_test.cpp trainer/safety/suite_test.cpp
              LIBS pav_safety)
target_compile_definitions(test_safety PRIVATE PAV_TRAINER_EXE="$<TARGET_FILE:pavtrainer>")
add_dependencies(test_safety pavtrainer)
if(CMAKE_COMPILER_IS_GNUCXX)  # command lines built with std::string +: GCC 12's false -Wrestrict (bug 105329)
  set_source_files_properties(trainer/safety/safety_test.cpp PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()
# Studies: experiment files, cells, the batch orchestration in process (the pool, the sbatch script), the batch
# command, analyze DIR, the safety suite as cells.
pav_add_tests(test_study SOURCES trainer/study/study_test.cpp trainer/study/batch_test.cpp trainer/study/pool_test.cpp
                                 trainer/study/slurm_test.cpp trainer/study/sweep_test.cpp trainer/cli/batch_test.cpp
              LIBS pav_study nlohmann_json::nlohmann_json)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")  # command lines built with std::string +: GCC 12 bug 105329
  set_source_files_properties(trainer/cli/batch_test.cpp trainer/study/study_test.cpp trainer/study/batch_test.cpp
                              trainer/study/slurm_test.cpp trainer/study/sweep_test.cpp PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()
target_compile_definitions(test_study PRIVATE PAV_TRAINER_EXE="$<TARGET_FILE:pavtrainer>")
add_dependencies(test_study pavtrainer)
# The bad-input corpus alone: it needs only the executable, so it builds in seconds.
pav_add_tests(test_cli SOURCES trainer/cli/bad_input_test.cpp trainer/cli/results_test.cpp
                               trainer/cli/reliability_test.cpp trainer/cli/analyze_model_test.cpp
                               trainer/cli/sweep_test.cpp
              LIBS nlohmann_json::nlohmann_json pav_analysis)
target_compile_definitions(test_cli PRIVATE PAV_TRAINER_EXE="$<TARGET_FILE:pavtrainer>")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")  # command lines built with std::string +: GCC 12 bug 105329
  set_source_files_properties(trainer/cli/reliability_test.cpp trainer/cli/analyze_model_test.cpp
                              trainer/cli/sweep_test.cpp PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()
add_dependencies(test_cli pavtrainer)
find_package(SDL2 2.24 REQUIRED)
pav_add_tests(test_input SOURCES input/stick_test.cpp input/timeline_pilot_test.cpp input/autopilot_test.cpp
                                 input/human_operator_test.cpp input/replay_pilot_test.cpp input/joystick_test.cpp
                                 input/sdl_events_test.cpp
              LIBS pav_input pav_session SDL2::SDL2)
# valijson's json_pointer.hpp inlines std::string::replace, which trips GCC 12's false -Wrestrict
# (GCC bug 105329); only the files that include it are exempted (session_stream_test.cpp, flight_plot_test.cpp:
# the same false positive from std::string concatenation).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(recordings/json/schema_test.cpp recordings/session/frame_fields_test.cpp trainer/session/runner_test.cpp
                              recordings/session/session_stream_test.cpp trainer/render/charts/flight_plot_test.cpp
                              PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()

# The Python receiver of haptics/README.md against the trainer's stream (when python3 is there).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME "haptics: the README's Python receiver decodes every packet the trainer sends"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/haptics/readme_receiver_test.py
                   $<TARGET_FILE:pavtrainer> ${PROJECT_SOURCE_DIR}/haptics/README.md ${CMAKE_CURRENT_BINARY_DIR}/readme_receiver)
  set_tests_properties("haptics: the README's Python receiver decodes every packet the trainer sends"
                       PROPERTIES LABELS functional)
endif()

# Every test case carries exactly one of [unit] and [functional] (else the discovery above loses or doubles it).
add_test(NAME "catch tags: every test case is [unit] or [functional], never both"
         COMMAND ${CMAKE_COMMAND} "-DEXECUTABLES=${PAV_TEST_EXECUTABLES}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_tags.cmake)
set_tests_properties("catch tags: every test case is [unit] or [functional], never both" PROPERTIES LABELS functional)

# The trainer as a user installs it: into a temporary prefix, run from a folder outside the source tree with
# PAVTRAINER_DATA unset, built-in scenario and pilot script by name. Needs pavtrainer built (scripts/test.sh).
add_test(NAME "install: the installed trainer flies a built-in scenario by name, away from the source tree"
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties("install: the installed trainer flies a built-in scenario by name, away from the source tree"
                     PROPERTIES LABELS functional)

# .clang-format is applied: every tracked source is as clang-format writes it (scripts/common.sh installs it).
find_program(PAV_CLANG_FORMAT clang-format REQUIRED)
add_test(NAME "format: every tracked C++ source is clang-formatted"
         COMMAND sh -c "git ls-files '*.cpp' '*.hpp' '*.inl' | xargs ${PAV_CLANG_FORMAT} --dry-run --Werror"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties("format: every tracked C++ source is clang-formatted" PROPERTIES LABELS unit)

# pavtrainer report: decimation, charts, pages, bad input; then the pages in headless Chromium
# (Debian's chromium, chromium-driver, python3-selenium from scripts/common.sh). The browser test is always
# registered: without chromium it fails, it is never skipped.
pav_add_tests(test_report SOURCES trainer/report/report_test.cpp LIBS pav_report)
target_compile_definitions(test_report PRIVATE PAV_TRAINER_EXE="$<TARGET_FILE:pavtrainer>")
add_dependencies(test_report pavtrainer)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")  # std::string + chains: GCC 12's false -Wrestrict (bug 105329)
  set_source_files_properties(trainer/report/report_test.cpp PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()
find_program(PAV_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)  # Debian's, with python3-selenium
if(NOT PAV_SYSTEM_PYTHON3)
  set(PAV_SYSTEM_PYTHON3 python3)
endif()
add_test(NAME "report: the pages load in headless Chromium with no console error and every chart's series"
         COMMAND ${PAV_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/trainer/report/report_browser_test.py
                 $<TARGET_FILE:pavtrainer> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report_browser)
set_tests_properties("report: the pages load in headless Chromium with no console error and every chart's series"
                     PROPERTIES LABELS functional TIMEOUT 900)
# Lessons, the course, progress, the debrief and the progress bar.
pav_add_tests(test_lessons SOURCES recordings/analysis/lesson_test.cpp trainer/session/lesson_test.cpp
                                   trainer/cli/lessons_test.cpp
              LIBS pav_scenario pav_formats pav_record pav_analysis pav_session nlohmann_json::nlohmann_json valijson)
target_compile_definitions(test_lessons PRIVATE PAV_TRAINER_EXE="$<TARGET_FILE:pavtrainer>")
add_dependencies(test_lessons pavtrainer)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")  # std::string concatenation in tests: GCC 12's false -Wrestrict (105329)
  set_source_files_properties(recordings/analysis/lesson_test.cpp trainer/session/lesson_test.cpp trainer/cli/lessons_test.cpp
                              PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()
# The live view and the debrief video: the window tests start their own Xvfb when there is no
# DISPLAY (tests/trainer/view/view_test.cpp: race-free under ctest -j), ffprobe checks the videos.
# The window tests' keys and close box are real X events (XTEST and XSendEvent, trainer/view/x_keys.cpp): X11
# and Xtst for this executable only.
find_package(X11 REQUIRED)
if(NOT X11_Xtst_FOUND)
  message(FATAL_ERROR "test_view needs the XTEST library and headers (Debian: libxtst-dev, scripts/common.sh)")
endif()
pav_add_tests(test_view SOURCES trainer/view/view_test.cpp trainer/view/keyboard_test.cpp
                               trainer/view/questionnaire_test.cpp trainer/view/sagat_page_test.cpp
                               trainer/view/x_keys.cpp
              LIBS pav_view pav_session SDL2::SDL2 X11::X11 X11::Xtst)
target_compile_definitions(test_view PRIVATE PAV_TRAINER_EXE="$<TARGET_FILE:pavtrainer>")
add_dependencies(test_view pavtrainer)

# Vertiports, the airspace columns of analyze, the per-frame wind, footprint buildings.
pav_add_tests(test_airways SOURCES trainer/cli/airspace_columns_test.cpp trainer/session/wind_frames_test.cpp
                                   trainer/session/vertiport_flight_test.cpp trainer/world/prism_test.cpp
              LIBS pav_session nlohmann_json::nlohmann_json)
target_compile_definitions(test_airways PRIVATE PAV_TRAINER_EXE="$<TARGET_FILE:pavtrainer>")
add_dependencies(test_airways pavtrainer)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")  # std::string + chains: GCC 12's false -Wrestrict (bug 105329)
  set_source_files_properties(trainer/session/vertiport_flight_test.cpp trainer/cli/airspace_columns_test.cpp
                              trainer/world/prism_test.cpp trainer/session/wind_frames_test.cpp
                              PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()

# The MCAP writer's records (unit), and the export read back by the MCAP TypeScript library under
# Node (tests/recordings/mcap_reader: its packages installed by scripts/test.sh with `npm ci`, never at build
# time). Without node or the packages the test fails, naming what is missing; it is never skipped.
pav_add_tests(test_mcap SOURCES recordings/mcap/writer_test.cpp LIBS pav_mcap pav_haptics PkgConfig::ZSTD TAGS unit)
find_program(PAV_NODE node)
if(NOT PAV_NODE)
  set(PAV_NODE node)
endif()
add_test(NAME "mcap: the MCAP TypeScript library reads pavtrainer export --mcap back (summary, indexes, schemas, counts, values, truncation)"
         COMMAND ${PAV_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/recordings/mcap_reader/read_mcap.mjs
                 $<TARGET_FILE:pavtrainer> ${CMAKE_CURRENT_BINARY_DIR}/mcap_reader)
set_tests_properties("mcap: the MCAP TypeScript library reads pavtrainer export --mcap back (summary, indexes, schemas, counts, values, truncation)"
                     PROPERTIES LABELS functional TIMEOUT 600)
add_test(NAME "mcap: the Lichtblick layout in docs/lichtblick shows only topics and series a replay --mcap file has"
         COMMAND ${PAV_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/recordings/mcap_reader/layout.mjs $<TARGET_FILE:pavtrainer>
                 ${PROJECT_SOURCE_DIR}/docs/lichtblick/pavtrainer-layout.json ${CMAKE_CURRENT_BINARY_DIR}/mcap_layout)
set_tests_properties("mcap: the Lichtblick layout in docs/lichtblick shows only topics and series a replay --mcap file has"
                     PROPERTIES LABELS functional TIMEOUT 300)
