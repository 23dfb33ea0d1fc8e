# pav_report: `pavtrainer report`, a self-contained HTML page (inline SVG) of a session or a folder of sessions.
# Pages (session_page, folder_page) built of the page skeleton (html), the maps (map_svg, a function per
# layer), the safety section and the charts (svg). It reuses the flight plot's series (pav_render), the city
# and traffic (pav_world), the one session analysis (pav_analysis), the study index and the safety suite;
# never trainer/session.
add_library(pav_report report.cpp decimation.cpp html.cpp map_svg.cpp session_page.cpp folder_page.cpp
                       safety_section.cpp svg.cpp)
target_include_directories(pav_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_report PUBLIC pav_safety pav_study pav_render pav_world pav_analysis pav_version
                                 PRIVATE pav_warnings)
# Long chains of std::string + trip GCC 12's false -Wrestrict (bug 105329), as elsewhere in the tree.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(report.cpp html.cpp map_svg.cpp session_page.cpp folder_page.cpp safety_section.cpp
                              svg.cpp PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()
