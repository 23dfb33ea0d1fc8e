# pav_analysis: what a session means: metrics, the running summary, the debrief, analyze's rows and
# aggregates, lessons and their scoring, progress, the airspace metrics, a session read back with its summary
# recomputed, the one analysis pass that analyze, report, progress and the study index share
# (session_analysis), the recorded haptic cue, analyze's per-session lines. Never includes trainer/.
add_library(pav_analysis metrics.cpp tlx_model.cpp sagat_model.cpp running_summary.cpp debrief.cpp analysis.cpp progress.cpp lesson.cpp
                         airspace_metrics.cpp session_read.cpp session_analysis.cpp recorded_cue.cpp tables.cpp
                         mixed_model.cpp mcnemar.cpp)
target_include_directories(pav_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_analysis PUBLIC pav_record pav_formats pav_scenario pav_haptics_law Eigen3::Eigen
                                   PRIVATE nlohmann_json::nlohmann_json pav_warnings)
