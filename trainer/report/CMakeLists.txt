# pav_report: `pavtrainer report`, a self-contained HTML page (inline SVG) of a session or a folder of sessions.
# It reuses the flight plot's series (pav_render), the city and traffic (pav_world), the recorded haptic cue
# (pav_session) and the analyze machinery (pav_analysis).
add_library(pav_report report.cpp svg.cpp)
target_include_directories(pav_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_report PUBLIC pav_session pav_safety pav_study pav_render pav_world pav_analysis PRIVATE pav_warnings)
# Long chains of std::string + trip GCC 12's false -Wrestrict (bug 105329), as elsewhere in the tree.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(report.cpp svg.cpp PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()
