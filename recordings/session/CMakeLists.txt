# pav_record: the session: its types (frames, events, summary), the streaming writer, the SAX reader, the
# crash-safe journal, atomic writes and the output policy (docs/session-format.md). No analysis: a summary is
# computed by pav_analysis and handed in. Its .cpp files read and write the JSON session format (nlohmann);
# its headers do not include it.
add_library(pav_record session.cpp session_io.cpp tlx.cpp journal.cpp atomic_file.cpp output_policy.cpp)
target_include_directories(pav_record PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_record PUBLIC pav_scenario pav_formats pav_input pav_vehicle Eigen3::Eigen
                                 PRIVATE nlohmann_json::nlohmann_json pav_warnings)
